"""Granularity of the response stage (workflow/rules/response.smk, studies.smk): one job per
speed for all the wheels it computes (one process start-up for the wheels): the main study's
wheels, or those a study variant changes, so that a variant of one wheel computes that wheel
only. Dry runs of the default config in a copy of the repository."""

from __future__ import annotations

import subprocess
import sys

import pytest

from workflow_helpers import ROOT, copy_repo, dry_run

WHEELS = ("straight_web", "curved_web", "wheelset")


def test_a_response_job_imports_no_scipy():
    """What the response script imports (workflow/scripts/response.py) loads no scipy module:
    scipy.sparse alone costs about 0.2 s of start-up in each job."""
    code = ("import sys\nfrom rollnoise import datasets, interaction, mobility, progress\n"
            "print(sorted({m.split('.')[0] + '.' + m.split('.')[1] for m in sys.modules\n"
            "              if m.startswith('scipy.')}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={"PYTHONPATH": str(ROOT / "src")}).stdout.strip()
    assert out == "[]", out


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    return copy_repo(tmp_path_factory.mktemp("response_jobs_repo"))


@pytest.mark.workflow
def test_one_main_study_response_job_per_speed_serves_every_wheel(repo):
    targets = [f"results/{w}/response/{v}.nc" for w in WHEELS for v in (80, 350)]
    jobs = [j for j in dry_run(repo, *targets) if j.rule == "response"]
    assert sorted(j.wildcards["speed"] for j in jobs) == ["350", "80"]
    for job in jobs:
        speed = job.wildcards["speed"]
        assert sorted(job.output) == sorted(f"results/{w}/response/{speed}.nc" for w in WHEELS)
        assert sorted(p for p in job.input if p.endswith("modes.nc")) == \
            sorted(f"results/{w}/modes.nc" for w in WHEELS)
        assert job.log == [f"logs/response/{speed}.log"]


@pytest.mark.workflow
def test_a_variant_of_one_wheel_computes_that_wheel_only(repo):
    studies = repo / "one_wheel_studies"
    studies.mkdir(exist_ok=True)
    (studies / "web.tsv").write_text(
        "variant\twheel.straight_web.dimensions.web_thickness\nthin\t0.022\n")
    (repo / "one_wheel_studies.yaml").write_text("studies_dir: one_wheel_studies\n")
    jobs = dry_run(repo, "results/studies/web/thin/straight_web/swl.nc", "--configfile",
                   "config/config.yaml", "one_wheel_studies.yaml")
    assert "response" not in {j.rule for j in jobs}             # the main study's: none
    responses = [j for j in jobs if j.rule.startswith("study_response")]
    assert {j.rule for j in responses} == {"study_response_web_thin"}
    assert len(responses) == 50                                 # one job per speed
    assert all(j.output == [f"results/studies/web/thin/straight_web/response/"
                            f"{j.wildcards['speed']}.nc"] for j in responses)


@pytest.mark.workflow
def test_a_variant_of_every_wheel_runs_one_job_per_speed(repo):
    """A track variant changes every wheel's responses: one job per speed computes them all,
    reading the main study's modes (the variant changes no wheel stage)."""
    jobs = dry_run(repo, *[f"results/studies/pad_stiffness/soft_100MN/{w}/swl.nc"
                           for w in WHEELS], "--configfile", "config/config.yaml",
                   "--config", 'studies=["pad_stiffness"]')
    responses = [j for j in jobs if j.rule.startswith("study_response")]
    assert {j.rule for j in responses} == {"study_response_pad_stiffness_soft_100MN"}
    assert len(responses) == 50
    for job in responses:
        speed = job.wildcards["speed"]
        assert sorted(job.output) == sorted(
            f"results/studies/pad_stiffness/soft_100MN/{w}/response/{speed}.nc" for w in WHEELS)
        assert sorted(p for p in job.input if p.endswith("modes.nc")) == \
            sorted(f"results/{w}/modes.nc" for w in WHEELS)
        assert job.log == [f"logs/studies/pad_stiffness/soft_100MN/response/{speed}.log"]
