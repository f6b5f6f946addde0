"""Radiation of a wheel's modes (rule radiation): per-n radiation efficiencies of the radial
and axial surfaces and the modal radiation resistance at one-third-octave centres,
frequency chunks solved in worker processes.
"""

from __future__ import annotations

import itertools
import os
import time

import numpy as np
import xarray as xr

from rollnoise import datasets
from rollnoise.radiation.boundary import (
    AXIAL_TAGS,
    RADIAL_TAGS,
    RIGID_TAGS,
    boundary_from_mesh,
    modal_normal_shapes,
    surface_area,
    surface_mask,
)
from rollnoise.radiation.elements import as_boundary
from rollnoise.radiation.kernels import phi_points
from rollnoise.radiation.solver import (
    AIR_DENSITY,
    SOUND_SPEED,
    RadiationProblem,
    surface_mean_square,
)


# ----------------------------------------------------------------------------- wheel results
def third_octave_centres(low: float = 10.0, high: float = 10000.0) -> np.ndarray:
    """Exact one-third-octave centre frequencies (IEC 61260-1 base 10) from ``rollnoise.bands``."""
    from rollnoise import bands

    return bands.third_octave_bands(low, high)["centre"]


_GROUPS: dict = {}  # this process's set-up of the boundary groups of one wheel_radiation call
_CALLS = itertools.count()


def _group_setup(key, bds, sel, fmax, rho0, c0, chief_seed):
    """Right-hand sides, surface norms and the :class:`RadiationProblem` (CHIEF rings and the
    frequency-independent quadrature) of one boundary group, built once per process.

    A group's frequencies are split into several tasks for load balance; without the cache
    every task would build the same problem again (0.3–1 s of CPU each), and a group split
    over several tasks is built by the calling process before the workers fork (they inherit
    it), so no two workers build it. ``key`` = (call, group): entries of an earlier call are
    dropped.
    """
    if key not in _GROUPS:
        for old in [k for k in _GROUPS if k[0] != key[0]]:
            del _GROUPS[old]
        b = as_boundary(bds)
        psi = modal_normal_shapes(bds, sel)  # (n, E, 3, M)
        psi_r = psi * surface_mask(bds, RADIAL_TAGS)[None, :, None, None]
        psi_z = psi * surface_mask(bds, AXIAL_TAGS)[None, :, None, None]
        rhs = np.concatenate([psi, psi_r, psi_z], axis=-1)
        norm_r = rho0 * c0 * np.pi * surface_mean_square(b, np.moveaxis(psi_r, 0, 2))  # (n, M)
        norm_z = rho0 * c0 * np.pi * surface_mean_square(b, np.moveaxis(psi_z, 0, 2))
        problem = RadiationProblem(b, fmax, rho0=rho0, c0=c0, chief_seed=chief_seed)
        _ = problem.quadrature  # built here, reused by every frequency of the group
        _GROUPS[key] = rhs, norm_r, norm_z, problem
    return _GROUPS[key]


def _radiation_task(args):
    """Solve one boundary at some frequencies: R (n, f, M, M), σ_r, σ_z (n, f, M), counts, log."""
    key, bds, sel, freqs, fmax, rho0, c0, chief_seed = args
    M = sel.sizes["mode"]
    rhs, norm_r, norm_z, problem = _group_setup(key, bds, sel, fmax, rho0, c0, chief_seed)
    b = problem.boundary
    n_values = sel["n"].values.astype(int)
    R = np.zeros((n_values.size, freqs.size, M, M), complex)
    sr = np.full((n_values.size, freqs.size, M), np.nan)
    sz = np.full_like(sr, np.nan)
    lines = []
    for i, f in enumerate(freqs):  # one dense BEM problem per frequency
        start, cpu = time.perf_counter(), time.process_time()
        res = problem.solve(f, n_values, rhs)
        R[:, i] = res.resistance[:, :M, :M]
        with np.errstate(divide="ignore", invalid="ignore"):
            sr[:, i] = np.where(norm_r > 0, res.power[:, M:2 * M] / norm_r, np.nan)
            sz[:, i] = np.where(norm_z > 0, res.power[:, 2 * M:] / norm_z, np.nan)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
        lines.append(f"{f:9.2f} Hz: {b.n_elements} elements, {problem.chief_r.size} CHIEF rings,"
                     f" {wall:.1f} s ({cpu:.1f} s CPU)")
    count = np.full(freqs.size, b.n_elements), np.full(freqs.size, problem.chief_r.size)
    return R, sr, sz, count[0], count[1], lines


def _task_cost(bds, freqs, n_max: int, c0: float) -> float:
    """Relative CPU cost of a task, for the order of the tasks: the ring kernels dominate,
    (elements)² × φ points per frequency (:func:`~rollnoise.radiation.kernels.phi_points`)."""
    k = 2 * np.pi * np.asarray(freqs) / c0
    extent = 2 * float(bds["r"].max())
    return bds.sizes["bem_element"] ** 2 * sum(phi_points(kf, extent, n_max) for kf in k)


def wheel_radiation(mesh: xr.Dataset, modes: xr.Dataset, frequencies=None, *,
                    n_max: int | None = None, rho0: float = AIR_DENSITY, c0: float = SOUND_SPEED,
                    elements_per_wavelength: float = 6.0, subdivide: int = 1,
                    chief_seed: int = 0, workers: int = 1, log=None) -> xr.Dataset:
    """Per-n radiation efficiencies and modal radiation resistance of one wheel.

    For each frequency the boundary is the mesh outline refined to ≥ ``elements_per_wavelength``
    elements per wavelength at that frequency (FE edges as the coarsest; × ``subdivide``);
    one BEM solve per (frequency, all n) serves three sets of right-hand sides per mode j: the
    normal velocity ψ_j of the whole surface (→ R_n), of the radial surface (tread) only and of
    the axial surfaces (web and rim faces) only.

    - ``radiation_resistance`` R_n(i, j) = (π/ρ0c0)∫F_i* F_j sinϑ dϑ: W = q̇^H R_n q̇ for modal
      velocity amplitudes q̇ of the harmonic e^{inθ} (×½ for cos nθ; ×ω² for displacements).
    - ``sigma_radial_mode``/``sigma_axial_mode``: σ of mode j driven on that surface only,
      σ = W/(ρ0c0 S⟨v²⟩) with S⟨v²⟩ = π∫|ψ|² r ds over that surface.
    - ``sigma_radial``/``sigma_axial`` (the curves for eq. 36): the mean of the per-mode σ over the
      modes below fmax labelled radial (resp. axial), each thus normalised to unit ⟨v²⟩ on its
      surface; where an n has no mode of that label, the mean over all its modes below fmax
      (NaN if it has none).

    ``workers`` > 1 solves frequency chunks in that many processes (set OPENBLAS_NUM_THREADS=1).
    """
    missing = [v for v in ("boundary_shape", "label", "below_fmax", "f0") if v not in modes]
    if missing:
        raise ValueError(f"modes: missing {', '.join(missing)} (modes contract in "
                         "docs/architecture.md); rebuild modes.nc with rollnoise.modes")
    n_all = modes["n"].values.astype(int)
    n_values = n_all if n_max is None else n_all[n_all <= n_max]
    if n_values.size == 0:
        raise ValueError(f"wheel_radiation: no harmonic n <= {n_max} in modes (harmonics.max)")
    frequencies = (third_octave_centres() if frequencies is None
                   else np.atleast_1d(np.asarray(frequencies, float)))
    if not np.all(frequencies > 0):
        raise ValueError(f"wheel_radiation: frequencies must be > 0 Hz, got {frequencies}")
    sel = modes.sel(n=n_values)
    labels = sel["label"].values.astype(str)
    below = sel["below_fmax"].values.astype(bool)
    M = sel.sizes["mode"]

    # one boundary (and one CHIEF set) per refinement level
    groups: dict = {}
    for i, f in enumerate(frequencies):
        bds = boundary_from_mesh(mesh, f, elements_per_wavelength, c0, subdivide)
        key = tuple(np.bincount(bds["element_edge"].values))
        groups.setdefault(key, (bds, []))[1].append(i)

    nf, nn = frequencies.size, n_values.size
    resistance = np.zeros((nn, nf, M, M), complex)
    sig_r = np.full((nn, nf, M), np.nan)
    sig_z = np.full((nn, nf, M), np.nan)
    n_elements = np.zeros(nf, int)
    n_chief = np.zeros(nf, int)
    first = next(iter(groups.values()))[0]
    S_r = surface_area(first, surface_mask(first, RADIAL_TAGS))
    S_z = surface_area(first, surface_mask(first, AXIAL_TAGS))
    tasks, shared = [], []
    call = f"{os.getpid()}-{next(_CALLS)}"
    # interleaved frequency chunks, one CHIEF set per group
    for group, (bds, idx) in enumerate(groups.values()):
        fmax = float(frequencies[idx].max())
        chunks = 1 if workers <= 1 else min(len(idx), 3 * workers)  # small tail per worker
        setup = ((call, group), bds, sel[["boundary_shape"]])
        if chunks > 1:
            shared.append((*setup, fmax, rho0, c0, chief_seed))
        for w in range(chunks):
            part = idx[w::chunks]
            tasks.append((part, (*setup, frequencies[part], fmax, rho0, c0, chief_seed)))
    # largest first so that the last task to start is short
    tasks.sort(key=lambda t: -_task_cost(t[1][1], frequencies[t[0]], int(n_values.max()), c0))
    try:
        if workers > 1 and len(tasks) > 1:
            import concurrent.futures
            import multiprocessing

            for args in shared:  # built once, inherited by the forked workers
                _group_setup(*args)
            ctx = multiprocessing.get_context("fork")  # no re-import of the caller's __main__
            with concurrent.futures.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
                results = list(pool.map(_radiation_task, [t[1] for t in tasks]))
        else:
            results = [_radiation_task(t[1]) for t in tasks]
    finally:
        _GROUPS.clear()  # the set-up is kept only while this call runs
    for (part, _), (R, sr, sz, ne, nc, lines) in zip(tasks, results, strict=True):
        resistance[:, part], sig_r[:, part], sig_z[:, part] = R, sr, sz
        n_elements[part], n_chief[part] = ne, nc
        for line in lines if log is not None else ():
            log(line)

    def curve(sig, label):
        use = below & (labels == label)
        use = np.where(use.any(-1, keepdims=True), use, below)[:, None, :]
        use = use & np.isfinite(sig)
        count = use.sum(-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(count > 0, np.where(use, sig, 0.0).sum(-1) / count, np.nan)

    var = datasets.variable

    no_mode = "NaN: this n has no mode below fmax"
    no_motion = ("NaN: the mode has no normal velocity on this surface (the padding of "
                 "modes.nc, below_fmax = 0, has none anywhere)")
    nf_, nfm = ("n", "frequency"), ("n", "frequency", "mode")
    return xr.Dataset(
        {
            "sigma_radial": var(nf_, curve(sig_r, "radial"),
                                "radiation efficiency, radial motion of the tread", "1", no_mode),
            "sigma_axial": var(nf_, curve(sig_z, "axial"),
                               "radiation efficiency, axial motion of web and rim faces", "1",
                               no_mode),
            "sigma_radial_mode": var(nfm, sig_r, "radiation efficiency of the mode's tread "
                                     "normal velocity", "1", no_motion),
            "sigma_axial_mode": var(nfm, sig_z, "radiation efficiency of the mode's web and rim "
                                    "face normal velocity", "1", no_motion),
            "radiation_resistance": var(
                ("n", "frequency", "mode", "mode2"), resistance,
                "modal radiation resistance R_n, W = qdot^H R_n qdot for e^{in theta}", "s-1"),
            "S_radial": var((), S_r, "radiating area of radial motion (tread)", "m2"),
            "S_axial": var((), S_z, "radiating area of axial motion (web and rim faces)", "m2"),
            "boundary_elements": var(("frequency",), n_elements, "BEM elements used", "1"),
            "chief_rings": var(("frequency",), n_chief, "CHIEF rings used", "1"),
            "label": var(("n", "mode"), labels, "dominant direction of the mode", "1"),
            "f0": var(("n", "mode"), sel["f0"].values, "non-rotating natural frequency", "Hz"),
        },
        coords={"n": n_values, "frequency": ("frequency", frequencies,
                                             {"units": "Hz", "long_name": "frequency"}),
                "mode": np.arange(M), "mode2": np.arange(M)},
        attrs={"air_density": rho0, "sound_speed": c0,
               "elements_per_wavelength": elements_per_wavelength, "subdivide": int(subdivide),
               "sigma_definition": "mean over the modes below fmax of that label of the per-mode "
                                   "sigma, each normalised to unit <v^2> on its surface",
               "hub_bore": "rigid (v = 0) surfaces: " + " ".join(RIGID_TAGS),
               "formulation": "axi-harmonic collocation BEM with CHIEF, far-field power "
                              "(rollnoise.radiation; docs/bem.md)"},
    )
