"""CPU time of the wheel BEM (rule radiation) for one wheel: all σ_r,n, σ_z,n and modal R_n for
n = 0..10 at the one-third-octave centres 10 Hz–10 kHz, per frequency and in total.

Two measurements in one run: (1) every frequency solved in this process, in the rule's boundary
groups (one boundary and CHIEF set per refinement level), printing the CPU time of each group's
set-up and of each frequency; (2) the rule's driver ``wheel_radiation`` with ``workers``
processes, printing its wall time, its CPU time (this process plus its finished workers) and
the peak RSS of a worker. CPU times are the measure on a shared machine; the load average is
printed before and after.

Modes come from ``rollnoise.modes`` (straight-web wheel, 12 modes per n below 15 kHz);
``--inputs DIR`` takes ``DIR/mesh.nc`` and ``DIR/modes.nc`` of a study instead (e.g.
``results/curved_web``). ``--against REV`` also measures the ``src/`` of git revision REV in a
subprocess (same inputs, same run) and prints the per-frequency CPU ratio old/new and the
largest relative differences of σ and R_n between the two; ``--reference FILE`` compares with a
radiation.nc of a study as well.

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_radiation.py [workers]
        [--inputs results/straight_web] [--against REV] [--reference FILE]
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
import numpy as np  # noqa: E402

from rollnoise import datasets, radiation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
N_MAX, EPW = 10, 6.0


def inputs(directory):
    """(mesh, modes, wheel name) of a study directory, or the straight web built here."""
    if directory:
        d = Path(directory)
        return datasets.read(d / "mesh.nc"), datasets.read(d / "modes.nc"), d.name
    from rollnoise import fe, modes
    from rollnoise.geometry import load_profile
    from rollnoise.mesh import build_mesh

    mesh = build_mesh(load_profile(ROOT / "config/wheels/straight_web.yaml"), 0.01)
    mats = fe.assemble(mesh, fe.Material(2.1e11, 0.3, 7850.0))
    return mesh, modes.modal_basis(mesh, mats, list(range(N_MAX + 1)), fmax=15000.0), \
        "straight_web"


def per_frequency(mesh, modes):
    """CPU time of each frequency's solve and of each boundary group's set-up (one process)."""
    freqs = radiation.third_octave_centres(10, 10000)
    sel = modes.sel(n=[n for n in modes["n"].values if n <= N_MAX])
    groups = {}
    for f in freqs:
        bds = radiation.boundary_from_mesh(mesh, f, EPW)
        groups.setdefault(tuple(np.bincount(bds["element_edge"].values)), (bds, []))[1].append(f)
    rows, setup = [], 0.0
    for bds, fs in groups.values():
        start = time.process_time()
        b = radiation.as_boundary(bds)
        psi = radiation.modal_normal_shapes(bds, sel)
        rhs = np.concatenate([psi, psi * radiation.surface_mask(bds, radiation.RADIAL_TAGS)[
            None, :, None, None], psi * radiation.surface_mask(bds, radiation.AXIAL_TAGS)[
            None, :, None, None]], axis=-1)
        problem = radiation.RadiationProblem(b, max(fs), chief_seed=0)
        _ = getattr(problem, "quadrature", None)  # frequency-independent part, where cached
        setup += time.process_time() - start
        for f in fs:
            start = time.process_time()
            problem.solve(f, sel["n"].values.astype(int), rhs)
            rows.append((float(f), b.n_elements, int(problem.chief_r.size),
                         time.process_time() - start))
    return sorted(rows), setup


def whole_job(mesh, modes, workers):
    """(dataset, wall s, CPU s of this process and its finished workers) of wheel_radiation."""
    def cpu():
        own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF,
                                                    resource.RUSAGE_CHILDREN))
        return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime

    c0, w0 = cpu(), time.perf_counter()
    ds = radiation.wheel_radiation(mesh, modes, radiation.third_octave_centres(10, 10000),
                                   n_max=N_MAX, elements_per_wavelength=EPW, workers=workers)
    return ds, time.perf_counter() - w0, cpu() - c0


def max_rel_diff(a, b):
    """Largest relative differences of the σ variables and of R_n (scaled by √(R_ii R_jj))."""
    out = {}
    for name in ("sigma_radial", "sigma_axial", "sigma_radial_mode", "sigma_axial_mode"):
        x, y = a[name].values, b[name].values
        ok = np.isfinite(x) & np.isfinite(y)
        out[name] = float(np.max(np.abs(y[ok] / x[ok] - 1)))
    R0, R1 = a["radiation_resistance"].values, b["radiation_resistance"].values
    d = np.abs(np.diagonal(R0, axis1=-2, axis2=-1))
    scale = np.sqrt(d[..., :, None] * d[..., None, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        out["R_n (|dR_ij|/sqrt(R_ii R_jj))"] = float(np.nanmax(np.abs(R1 - R0) / scale))
    return out


def measure(mesh, modes, workers):
    """Both measurements as a JSON-able dict, and the driver's dataset."""
    rows, setup = per_frequency(mesh, modes)
    ds, wall, cpu = whole_job(mesh, modes, workers)
    rss = [resource.getrusage(w).ru_maxrss / 1e6 for w in (resource.RUSAGE_SELF,
                                                            resource.RUSAGE_CHILDREN)]
    return {"rows": rows, "setup": setup, "wall": wall, "cpu": cpu, "rss": rss}, ds


def against(rev, directory, workers):
    """measure() of the src/ of git revision ``rev`` in a subprocess: (report, dataset)."""
    tmp = Path(tempfile.mkdtemp(prefix="bench_radiation_"))
    tar = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], capture_output=True)
    if tar.returncode != 0:
        sys.exit(f"--against {rev}: {tar.stderr.decode().strip()}")
    subprocess.run(["tar", "-x", "-C", str(tmp)], input=tar.stdout, check=True)
    env = dict(os.environ, PYTHONPATH=str(tmp / "src"))
    subprocess.run([sys.executable, __file__, str(workers), "--inputs", directory,
                    "--save", str(tmp / "radiation.nc"), "--report", str(tmp / "report.json")],
                   env=env, check=True, stdout=subprocess.DEVNULL)
    return json.loads((tmp / "report.json").read_text()), datasets.read(tmp / "radiation.nc")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("workers", nargs="?", type=int, default=2)
    parser.add_argument("--inputs", help="directory with mesh.nc and modes.nc of a study")
    parser.add_argument("--against", help="git revision whose src/ is measured too")
    parser.add_argument("--reference", help="a radiation.nc to compare the results with")
    parser.add_argument("--save", help=argparse.SUPPRESS)  # used by --against
    parser.add_argument("--report", help=argparse.SUPPRESS)
    args = parser.parse_args()
    load = os.getloadavg()[0]
    mesh, modes, wheel = inputs(args.inputs)
    if args.against and not args.inputs:
        args.inputs = tempfile.mkdtemp(prefix="bench_radiation_inputs_")
        for name, ds in (("mesh", mesh), ("modes", modes)):
            ds.to_netcdf(Path(args.inputs) / f"{name}.nc", engine="netcdf4", auto_complex=True)
    old, old_ds = against(args.against, args.inputs, args.workers) if args.against else (
        None, None)
    new, ds = measure(mesh, modes, args.workers)
    if args.save:
        ds.to_netcdf(args.save, engine="netcdf4", auto_complex=True)
    if args.report:
        Path(args.report).write_text(json.dumps(new))
        return
    print(f"{wheel}: n = 0..{N_MAX}, {ds.sizes['frequency']} third-octave centres, "
          f"{ds.sizes['mode']} modes per n; load average {load:.1f} at the start")
    print("frequency (Hz)  elements  CHIEF  CPU (s)" + ("  old CPU (s)  old/new" if old else ""))
    for i, (f, ne, nc, t) in enumerate(new["rows"]):
        line = f"{f:14.1f}  {ne:8d}  {nc:5d}  {t:7.2f}"
        if old:
            line += f"  {old['rows'][i][3]:11.2f}  {old['rows'][i][3] / t:7.2f}"
        print(line)
    for label, rep in (("this code", new), (f"at {args.against}", old)):
        if rep is None:
            continue
        solves = sum(r[3] for r in rep["rows"])
        print(f"{label}: solves {solves:.1f} s CPU + set-up {rep['setup']:.1f} s in one process; "
              f"wheel_radiation with {args.workers} processes {rep['wall']:.1f} s wall, "
              f"{rep['cpu']:.1f} s CPU, peak RSS {rep['rss'][1]:.2f} GB per worker "
              f"({rep['rss'][0]:.2f} GB this process)")
    if old:
        ratio = sum(r[3] for r in old["rows"]) / sum(r[3] for r in new["rows"])
        print(f"same-run CPU ratio old/new: solves {ratio:.2f}, whole job "
              f"{old['cpu'] / new['cpu']:.2f}")
    for name, ref in ((f"at {args.against}", old_ds), (args.reference, args.reference)):
        if ref is None:
            continue
        ref = datasets.read(ref) if isinstance(ref, str) else ref
        for key, value in max_rel_diff(ref, ds).items():
            print(f"  max relative difference to {name}, {key}: {value:.1e}")
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
