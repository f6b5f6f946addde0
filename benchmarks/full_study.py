"""Time the whole study end to end from a clean clone: total wall time and the costliest rules.

    PYTHONPATH=src python benchmarks/full_study.py            # config/config.yaml (long)
    PYTHONPATH=src python benchmarks/full_study.py --quick    # config/quick.yaml
    options: --config FILE, --cores N (default 2), --keep (keep the clone), --workdir DIR

The committed HEAD is cloned into a temporary folder (a clean results/, logs/ and .snakemake/;
uncommitted changes are not measured: a warning says so) and `snakemake --cores N
--configfile FILE` runs there. Per-job wall times come from Snakemake's own log
(.snakemake/log/*.snakemake.log: the start stamp of each job and its "Finished jobid" stamp,
1 s resolution, covering cached rules that may not declare `benchmark:`); peak memory from the
`benchmark:` TSV files where rules declare them (max_rss, MB). Prints the total, the five most
expensive rules (summed over their jobs), what the response jobs spend before they compute
(start-up CPU: interpreter, Snakemake's preamble, imports; reading) against computing and
writing (their log lines), and the largest peak RSS. Not part of `make bench`
(it takes minutes).

The machine's speed is printed before and after the run: the CPU time of a fixed loop
(:func:`host_speed`: sixty 400 × 400 matrix products with tanh and three million Python
integer operations, one thread). On a shared virtual machine it varies by up to 1.8× within
an hour, and the study's wall time with it; compare runs by this number, not by the clock.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
RULE = re.compile(r"^(?:local)?rule (\w+):$")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
FINISHED = re.compile(r"^Finished jobid: (\d+)|^Finished job (\d+)\.")


def job_times(log: Path) -> list[tuple[str, float]]:
    """(rule, seconds) of every finished job in a Snakemake log."""
    started, rules, out = {}, {}, []
    stamp = rule = None
    for line in log.read_text().splitlines():
        if m := STAMP.match(line):
            stamp = dt.datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y")
        elif m := RULE.match(line):
            rule = m.group(1)
        elif (m := JOBID.match(line)) and rule is not None:
            started[m.group(1)], rules[m.group(1)] = stamp, rule
            rule = None
        elif m := FINISHED.match(line):
            job = m.group(1) or m.group(2)
            if job in started:
                out.append((rules[job], (stamp - started[job]).total_seconds()))
    return out


JOB_LOG = re.compile(r"start-up ([\d.]+) s CPU, roughness and contact filter read in ([\d.]+) s")
WHEEL_LOG = re.compile(r"read ([\d.]+) s, mobility ([\d.]+) s, response ([\d.]+) s, "
                       r"written ([\d.]+) s")
RESPONSE_PARTS = ("start-up (CPU)", "read", "wheel models", "response", "write")


def response_parts(workdir: Path) -> tuple[int, int, list[float]]:
    """(jobs, wheels, summed seconds per part of RESPONSE_PARTS) from the response jobs' own log
    lines (logs/response/*.log): the CPU spent before the script's first line (interpreter,
    Snakemake's preamble, imports), then the wall time of each step, summed over the wheels of
    each job (the shared roughness and contact-filter reads count as read)."""
    sums, jobs, wheels = [0.0] * len(RESPONSE_PARTS), 0, 0
    for path in (workdir / "logs" / "response").glob("*.log"):
        text = path.read_text()
        if match := JOB_LOG.search(text):
            jobs += 1
            sums[0] += float(match.group(1))
            sums[1] += float(match.group(2))
        for match in WHEEL_LOG.finditer(text):
            wheels += 1
            sums[1:] = [a + float(b) for a, b in zip(sums[1:], match.groups(), strict=True)]
    return jobs, wheels, sums


def peak_rss(workdir: Path) -> list[tuple[float, str]]:
    """(max_rss MB, benchmark file) from every Snakemake benchmark TSV in the clone."""
    out = []
    for path in list(workdir.glob("results/**/*.tsv")) + list(workdir.glob("logs/**/*.tsv")):
        with path.open() as handle:
            rows = list(csv.DictReader(handle, delimiter="\t"))
        if rows and "max_rss" in rows[0]:
            try:
                out.append((float(rows[0]["max_rss"]), str(path.relative_to(workdir))))
            except ValueError:
                continue
    return sorted(out, reverse=True)


def host_speed() -> float:
    """CPU seconds of a fixed loop of numpy and plain-Python work (one BLAS thread): the
    machine's speed at the time, to compare wall times measured at different times."""
    code = ("import time, numpy as np\n"
            "t = time.process_time()\n"
            "a = np.random.default_rng(0).standard_normal((400, 400))\n"
            "for _ in range(60): a = np.tanh(a @ a / 400.0)\n"
            "s = 0\n"
            "for i in range(3_000_000): s += i * i\n"
            "print(time.process_time() - t)\n")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True)
    return float(out.stdout)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="use config/quick.yaml")
    parser.add_argument("--config", default=None)
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--keep", action="store_true")
    parser.add_argument("--workdir", default=None)
    args = parser.parse_args()
    config = args.config or ("config/quick.yaml" if args.quick else "config/config.yaml")
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                           capture_output=True, text=True).stdout.strip()
    if dirty:
        print("warning: uncommitted changes are not measured (the committed HEAD is cloned)")
    base = Path(args.workdir or tempfile.mkdtemp(prefix="rollnoise_study_"))
    clone = base / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone,
                            capture_output=True, text=True).stdout.strip()
    env = {**os.environ, "PYTHONPATH": str(clone / "src"), "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "snakemake", "--cores", str(args.cores), "--configfile", config]
    load = os.getloadavg()[0]
    before = host_speed()
    print(f"commit {commit}; {' '.join(cmd[2:])} in {clone}; load average {load:.1f} on "
          f"{os.cpu_count()} cores; host speed {before:.2f} CPU-s (fixed loop)", flush=True)
    earlier = resource.getrusage(resource.RUSAGE_CHILDREN)  # git and the loop so far
    start = time.perf_counter()
    run = subprocess.run(cmd, cwd=clone, env=env, capture_output=True, text=True)
    total = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)   # + Snakemake and all its jobs
    cpu = (usage.ru_utime + usage.ru_stime) - (earlier.ru_utime + earlier.ru_stime)
    if run.returncode != 0:
        print(run.stderr[-4000:])
        print(f"snakemake failed after {total:.0f} s (clone kept: {clone})")
        return 1
    logs = sorted((clone / ".snakemake" / "log").glob("*.snakemake.log"))
    jobs = job_times(logs[-1]) if logs else []
    per_rule: dict[str, list[float]] = defaultdict(list)
    for rule, seconds in jobs:
        per_rule[rule].append(seconds)
    ranked = sorted(per_rule.items(), key=lambda item: -sum(item[1]))
    size = sum(p.stat().st_size for p in (clone / "results").rglob("*") if p.is_file())
    print(f"total {total:.0f} s wall ({total / 60:.1f} min), {cpu:.0f} CPU-s, for {len(jobs)} "
          f"jobs; results/ {size / 1e6:.0f} MB; load average at the end {os.getloadavg()[0]:.1f}; "
          f"host speed {before:.2f} CPU-s before, {host_speed():.2f} after")
    print("five most expensive rules (job wall time summed over jobs, Snakemake log):")
    for rule, times in ranked[:5]:
        print(f"  {rule:40s} {sum(times):8.0f} s  ({len(times)} jobs, longest {max(times):.0f} s)")
    count, wheels, parts = response_parts(clone)
    if count:
        summed = sum(per_rule.get("response", []))
        print(f"response jobs ({count}, {wheels} wheel-speeds), summed: " + ", ".join(
            f"{name} {value:.0f} s" for name, value in zip(RESPONSE_PARTS, parts, strict=True))
            + f"; the rest of their {summed:.0f} s in Snakemake's log ({summed - sum(parts):.0f}"
            " s) is process launch and exit, waiting for a core and the log's 1 s resolution")
    rss = peak_rss(clone)
    if rss:
        print(f"largest peak RSS among rules with benchmark files: {rss[0][0]:.0f} MB "
              f"({rss[0][1]})")
    if not args.keep and args.workdir is None:
        shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
