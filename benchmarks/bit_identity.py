"""Behaviour unchanged: the tiny study (tests/data/tiny/config.yaml, with its parameter
studies) run in a clone of REF and in the working tree gives bit-identical datasets.

    python benchmarks/bit_identity.py REF [--keep DIR] [--targets all studies]

Both trees are built with the same interpreter (this one), each with its own ``src`` first on
PYTHONPATH. Every ``.nc`` file of either tree must exist in the other with the same variables,
dims, dtypes, values (bitwise, NaN-aware) and attributes; of the dataset attributes only the
provenance of the run itself is left out (``created``, ``git_commit``, and the SHA-256 of the
input files in ``inputs``, which change with the upstream ``created``; the input paths are
compared). Tables and reports (``.csv``, ``.md``) must be byte-identical but for the commit a
report names. Exit status 0 when
everything matches, 1 with one line per difference otherwise.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TINY = "tests/data/tiny/config.yaml"
#: dataset attributes that describe the run, not the result
RUN_ATTRS = ("created", "git_commit", "inputs")
#: the commit a report names (results.md), the one run attribute of the text outputs
RUN_TEXT = re.compile(rb"\(git (?:[0-9a-f]{7,40}|unknown)")


def copy_working_tree(dst: Path) -> Path:
    """The files git knows of (tracked, and untracked but not ignored), as a clone would."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others",
                             "--exclude-standard"], cwd=ROOT, capture_output=True,
                            check=True).stdout.decode().split("\0")
    for rel in filter(None, listed):
        if (ROOT / rel).is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / rel, dst / rel)
    return dst


def clone(ref: str, dst: Path) -> Path:
    commit = subprocess.run(["git", "rev-parse", "--verify", f"{ref}^{{commit}}"], cwd=ROOT,
                            capture_output=True, text=True, check=True).stdout.strip()
    subprocess.run(["git", "clone", "-q", "--no-checkout", str(ROOT), str(dst)], check=True)
    subprocess.run(["git", "checkout", "-q", commit], cwd=dst, check=True)
    return dst


def build(repo: Path, targets: list[str]) -> None:
    env = {**os.environ, "PYTHONPATH": str(repo / "src"), "MPLBACKEND": "Agg"}
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-c2", *targets, "--configfile",
                           TINY], cwd=repo, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{repo}: snakemake failed\n{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}")


def _same(a, b) -> bool:
    try:
        return bool(np.array_equal(a, b, equal_nan=True))
    except TypeError:
        return bool(np.array_equal(a, b))


def _attrs_differ(a: dict, b: dict, skip=()) -> list[str]:
    keys = (set(a) | set(b)) - set(skip)
    return sorted(k for k in keys if k not in a or k not in b or not _same(a[k], b[k]))


def compare_datasets(a_path: Path, b_path: Path) -> list[str]:
    from rollnoise import datasets

    a, b = datasets.read(a_path), datasets.read(b_path)
    out = []
    if set(a.variables) != set(b.variables):
        out.append(f"variables {sorted(set(a.variables) ^ set(b.variables))}")
    for name in sorted(set(a.variables) & set(b.variables), key=str):
        x, y = a[name], b[name]
        if x.dims != y.dims or x.dtype != y.dtype:
            out.append(f"{name}: dims/dtype {x.dims} {x.dtype} vs {y.dims} {y.dtype}")
        elif not _same(x.values, y.values):
            out.append(f"{name}: values differ")
        if differ := _attrs_differ(x.attrs, y.attrs):
            out.append(f"{name}: attributes {differ}")
    if differ := _attrs_differ(a.attrs, b.attrs, skip=RUN_ATTRS):
        out.append(f"attributes {differ}")
    paths = [[item["path"] for item in json.loads(ds.attrs.get("inputs", "[]"))]
             for ds in (a, b)]
    if paths[0] != paths[1]:
        out.append(f"input paths {paths[0]} vs {paths[1]}")
    return out


def compare(ref: Path, new: Path) -> tuple[int, list[str]]:
    """(files compared, differences) of the results of two built trees."""
    def files(repo):
        root = repo / "results"
        return {p.relative_to(root) for p in root.rglob("*") if p.is_file()
                and p.suffix in (".nc", ".csv", ".md") and "benchmarks" not in p.parts}

    have = [files(ref), files(new)]
    problems = [f"{rel}: only in {side}" for side, only in (("REF", have[0] - have[1]),
                                                            ("working tree", have[1] - have[0]))
                for rel in sorted(only)]
    both = sorted(have[0] & have[1])
    for rel in both:
        a, b = ref / "results" / rel, new / "results" / rel
        if rel.suffix == ".nc":
            problems += [f"{rel}: {p}" for p in compare_datasets(a, b)]
        elif RUN_TEXT.sub(b"(git", a.read_bytes()) != RUN_TEXT.sub(b"(git", b.read_bytes()):
            problems.append(f"{rel}: content differs")
    return len(both), problems


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("ref", help="git revision to compare with (e.g. main)")
    parser.add_argument("--keep", type=Path, help="build in DIR and keep it (default: a "
                        "temporary directory, removed afterwards)")
    parser.add_argument("--targets", nargs="+", default=["all", "studies"])
    args = parser.parse_args(argv)
    work = args.keep or Path(tempfile.mkdtemp(prefix="bit_identity_"))
    try:
        ref = clone(args.ref, work / "ref")
        new = copy_working_tree(work / "new")
        for repo in (ref, new):
            build(repo, args.targets)
        n, problems = compare(ref, new)
    finally:
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)
    for line in problems:
        print(line)
    print(f"{n} files compared with {args.ref}: "
          f"{'bit-identical' if not problems else f'{len(problems)} differences'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
