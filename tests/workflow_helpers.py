"""Helpers of the workflow tests: a temporary copy of the repository, snakemake in a
subprocess, and the jobs of a dry run parsed from its output."""

from __future__ import annotations

import dataclasses
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TINY = "tests/data/tiny/config.yaml"


def copy_repo(dst: Path) -> Path:
    """Copy the files git knows of (tracked, and untracked but not ignored) to ``dst``: the
    working tree as a fresh clone would see it, without results/, logs/ or .snakemake/."""
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
        capture_output=True, check=True).stdout.decode().split("\0")
    for rel in filter(None, listed):
        src = ROOT / rel
        if src.is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    return dst


def env(repo: Path, **extra) -> dict:
    return {**os.environ, "PYTHONPATH": str(repo / "src"), "MPLBACKEND": "Agg", **extra}


def snakemake(repo: Path, *args, check: bool = True, timeout: float = 300, **extra_env):
    """Run ``python -m snakemake ARGS`` in ``repo``; return the CompletedProcess."""
    proc = subprocess.run([sys.executable, "-m", "snakemake", *map(str, args)], cwd=repo,
                          env=env(repo, **extra_env), capture_output=True, text=True,
                          timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(map(str, args))} failed:\n"
                             f"{proc.stdout[-3000:]}\n{proc.stderr[-6000:]}")
    return proc


@dataclasses.dataclass
class Job:
    rule: str
    input: list[str]
    output: list[str]
    reason: str
    wildcards: dict[str, str]
    log: list[str] = dataclasses.field(default_factory=list)
    benchmark: str = ""


_BLOCK = re.compile(r"^(?:local)?rule (\w+):\n((?:[ \t]+\S.*\n?)*)", re.MULTILINE)


def parse_dry_run(text: str) -> list[Job]:
    """Jobs of a ``snakemake -n`` listing (one ``rule NAME:`` block per job)."""
    jobs = []
    for match in _BLOCK.finditer(text):
        fields = {}
        for line in match.group(2).splitlines():
            key, sep, value = line.strip().partition(": ")
            if sep:
                fields[key] = value
        wildcards = dict(item.split("=", 1) for item in fields.get("wildcards", "").split(", ")
                         if "=" in item)
        jobs.append(Job(match.group(1),
                        [p for p in fields.get("input", "").split(", ") if p],
                        [p for p in fields.get("output", "").split(", ") if p],
                        fields.get("reason", ""), wildcards,
                        [p for p in fields.get("log", "").split(", ") if p],
                        fields.get("benchmark", "")))
    return jobs


def dry_run(repo: Path, *args) -> list[Job]:
    """Jobs a dry run with all rerun triggers schedules (``all`` excluded)."""
    proc = snakemake(repo, "-n", *args, "--rerun-triggers", "params", "input", "code", "mtime")
    text = proc.stdout + proc.stderr
    jobs = [j for j in parse_dry_run(text) if j.rule != "all"]
    if not jobs:
        assert "Nothing to be done" in text, text[-3000:]
    return jobs
