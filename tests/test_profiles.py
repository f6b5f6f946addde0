"""Execution profiles: the SLURM profile's settings drive a cluster executor.
SLURM itself is not available in CI, so the profile is run with the generic cluster executor
(snakemake-executor-plugin-cluster-generic) whose submit command starts each job script as a
local background process and records the resources it was given."""

from __future__ import annotations

import re

import pytest
import yaml

from workflow_helpers import ROOT, TINY, copy_repo, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

SUBMIT = """#!/usr/bin/env bash
# submit.sh RULE MEM_MB RUNTIME THREADS JOBSCRIPT: record the request, run the job detached
echo "$1 $2 $3 $4" >> "$(dirname "$0")/submitted.txt"
nohup bash "$5" > "$5.out" 2>&1 &
echo "local-$!"
"""


def _cluster_profile(slurm: dict, directory, submit_cmd: str = "true") -> None:
    """The SLURM profile with the generic cluster executor in its place (no SLURM in CI)."""
    directory.mkdir(exist_ok=True)
    local = {**slurm, "executor": "cluster-generic", "jobs": 2, "latency-wait": 5,
             "seconds-between-status-checks": 1, "cluster-generic-submit-cmd": submit_cmd}
    (directory / "config.yaml").write_text(yaml.safe_dump(local))


def _requested(repo, profile, *targets) -> dict[str, set[tuple[int, int]]]:
    """(mem_mb, runtime) of every job of a dry run under ``profile``, by rule."""
    proc = snakemake(repo, "-n", "--workflow-profile", profile, "--configfile", TINY,
                     "--", *targets)
    out = {}
    for rule, block in re.findall(r"^rule (\w+):\n(.*?)(?=^\S|\Z)", proc.stdout + proc.stderr,
                                  re.M | re.S):
        if m := re.search(r"resources: .*\bmem_mb=(\d+)\b.*\bruntime=(\d+)\b", block):
            out.setdefault(rule, set()).add((int(m.group(1)), int(m.group(2))))
    return out


def test_slurm_profile_runs_through_a_cluster_executor(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    repo = copy_repo(tmp_path / "repo")
    slurm = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    assert slurm["executor"] == "slurm"
    profile = tmp_path / "profile"
    profile.mkdir()
    (profile / "submit.sh").write_text(SUBMIT)
    _cluster_profile(slurm, profile, f"bash {profile / 'submit.sh'} {{rule}} "
                                     f"{{resources.mem_mb}} {{resources.runtime}} {{threads}}")

    targets = ["results/straight_web/matrices.nc"]
    planned = _requested(repo, profile, *targets)
    snakemake(repo, *targets, "--workflow-profile", profile, "--configfile", TINY)
    for t in targets:
        assert (repo / t).is_file(), t
    submitted = {}
    for line in (profile / "submitted.txt").read_text().splitlines():
        rule, mem_mb, runtime, threads = line.split()
        submitted[rule] = (int(mem_mb), int(runtime), int(threads))
    assert set(submitted) == {"mesh", "matrices"}
    # the requests of the plan reach the executor: the profile's defaults for the mesh, the
    # rule's own resources for the matrices
    for rule, (mem_mb, runtime, _) in submitted.items():
        assert planned[rule] == {(mem_mb, runtime)}, rule
    default = slurm["default-resources"]
    assert submitted["mesh"][:2] == (default["mem_mb"], default["runtime"])
    assert submitted["matrices"][0] > submitted["mesh"][0]


def test_a_study_rule_requests_the_resources_of_its_stage(tmp_path):
    """A study's rules (use rule ... with) and a variant's response rule are other rules than
    the stage's: their cluster jobs must still request the stage's memory and run time (the
    wheelset's modes need more than the default), not the profile's defaults."""
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    slurm = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    _cluster_profile(slurm, tmp_path / "profile")
    requested = _requested(copy_repo(tmp_path / "repo"), tmp_path / "profile", "studies")
    default = (slurm["default-resources"]["mem_mb"], slurm["default-resources"]["runtime"])
    assert requested["modes"] != {default} and requested["response"] != {default}, requested
    variant_responses = [r for r in requested if r.startswith("study_response_")]
    assert variant_responses, sorted(requested)
    for rule in variant_responses:
        assert requested[rule] == requested["response"], rule
    stages = [r for r in requested if r.startswith("study_") and r[6:] in requested]
    assert {"study_modes", "study_matrices", "study_radiation"} <= set(stages), sorted(requested)
    for rule in stages:
        assert requested[rule] == requested[rule[6:]], rule


def _rule_threads() -> dict[str, int]:
    """The ``threads:`` of every rule in workflow/rules (the rules that run worker processes)."""
    out = {}
    for path in sorted((ROOT / "workflow/rules").glob("*.smk")):
        rule = None
        for line in path.read_text().splitlines():
            if m := re.match(r"^rule (\w+):", line):
                rule = m.group(1)
            elif (m := re.match(r"^\s+threads:\s*(\d+)", line)) and rule:
                out[rule] = int(m.group(1))
    return out


def test_slurm_profile_requests_the_threads_of_the_multi_process_rules():
    """The SLURM executor requests cpus_per_task where the profile gives one, else the rule's
    threads: no default and no rule setting may put a rule's worker processes on fewer CPUs."""
    threads = _rule_threads()
    assert {"modes", "radiation", "rail_radiation", "contact_filter"} <= set(threads), threads
    slurm = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    default = slurm.get("default-resources", {}).get("cpus_per_task")
    for rule, count in threads.items():
        given = slurm.get("set-resources", {}).get(rule, {}).get("cpus_per_task", default)
        assert given is None or given >= count, (rule, given, count)


@pytest.mark.workflow
def test_the_local_profile_is_found_from_the_repository_root():
    """Snakemake looks for the workflow profile in profiles/default next to the Snakefile: the
    greedy scheduler and the rerun triggers of profiles/default apply to a plain `snakemake`."""
    proc = snakemake(ROOT, "-n", "--configfile", TINY, check=False)
    text = proc.stdout + proc.stderr
    assert "Using workflow specific profile profiles/default" in text, text[-2000:]
    profile = yaml.safe_load((ROOT / "profiles/default/config.yaml").read_text())
    assert profile["scheduler"] == "greedy"
