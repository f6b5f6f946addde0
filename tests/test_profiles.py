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


def test_slurm_profile_runs_through_a_cluster_executor(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    repo = copy_repo(tmp_path / "repo")
    slurm = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    assert slurm["executor"] == "slurm"
    profile = tmp_path / "profile"
    profile.mkdir()
    (profile / "submit.sh").write_text(SUBMIT)
    local = {**slurm, "executor": "cluster-generic", "jobs": 2, "latency-wait": 5,
             "seconds-between-status-checks": 1,
             "cluster-generic-submit-cmd":
                 f"bash {profile / 'submit.sh'} {{rule}} {{resources.mem_mb}} "
                 f"{{resources.runtime}} {{threads}}"}
    (profile / "config.yaml").write_text(yaml.safe_dump(local))

    targets = ["results/straight_web/matrices.nc"]
    snakemake(repo, *targets, "--workflow-profile", profile, "--configfile", TINY)
    for t in targets:
        assert (repo / t).is_file(), t
    submitted = {}
    for line in (profile / "submitted.txt").read_text().splitlines():
        rule, mem_mb, runtime, threads = line.split()
        submitted[rule] = (int(mem_mb), int(runtime), int(threads))
    assert set(submitted) == {"mesh", "matrices"}
    # per-rule resources of the SLURM profile reach the executor, defaults elsewhere
    for rule, (mem_mb, runtime, _) in submitted.items():
        want = {**slurm["default-resources"], **slurm.get("set-resources", {}).get(rule, {})}
        assert (mem_mb, runtime) == (want["mem_mb"], want["runtime"]), rule
    assert submitted["matrices"][0] > submitted["mesh"][0]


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
