"""Modal basis with a different number of modes below fmax per n: each n solves only its own
modes, the rest of the common mode count is padding that no model, Campbell diagram or table
uses."""

import numpy as np
import pytest
import scipy.linalg as sla

from rollnoise import fe, modes, rotation
from structured_mesh import rectangle_mesh

STEEL = fe.Material(2.1e11, 0.3, 7850.0)
FMAX = 7300.0          # 3, 3, 2, 1, 1, 1 modes below it for n = 0..5 (see test_counts_per_n)
HARMONICS = range(6)
PROJECTIONS = ("gyroscopic", "centrifugal", "geometric_stiffness", "surface_gram_radial",
               "surface_gram_axial", "contact_shape", "point_shape", "boundary_shape",
               "kinetic_fraction")


@pytest.fixture(scope="module")
def setup():
    mesh = rectangle_mesh(0.15, 0.3, -0.02, 0.02, 10, 3, clamped=(3,), name="test_wheel")
    mats = fe.assemble(mesh, STEEL)
    assert modes.reduced_system(mats, 0)[0].shape[0] > 200      # the ARPACK path, not dense
    return mesh, mats, modes.modal_basis(mesh, mats, harmonics=HARMONICS, fmax=FMAX)


def _counts(mats):
    """Modes below FMAX per n from the dense generalized eigenproblem."""
    out = []
    for n in HARMONICS:
        K, M, _ = modes.reduced_system(mats, n)
        f = modes.frequencies_hz(sla.eigh(K.toarray(), M.toarray(), eigvals_only=True))
        out.append(int(np.count_nonzero(f < FMAX)))
    return out


def _mode_slice(name, count):
    """Index of the first ``count`` modes in a per-n array of ``name``."""
    axes = modes.MODE_AXES[name]
    ndim = {"contact_shape": 2, "point_shape": 3, "boundary_shape": 3,
            "kinetic_fraction": 2}.get(name, 2)
    index = [slice(None)] * ndim
    for axis in axes:
        index[axis] = slice(0, count)
    return tuple(index)


def test_counts_per_n(setup):
    _, mats, md = setup
    counts = _counts(mats)
    assert counts == [3, 3, 2, 1, 1, 1]
    assert md.sizes["mode"] == max(counts)
    np.testing.assert_array_equal(md["below_fmax"].values.sum(axis=1), counts)
    for n, count in zip(HARMONICS, counts, strict=True):
        # the modes of n come first, then the padding
        np.testing.assert_array_equal(md["below_fmax"].sel(n=n).values,
                                      np.arange(md.sizes["mode"]) < count)


def test_padding_is_finite_and_empty(setup):
    _, _, md = setup
    pad = ~md["below_fmax"].values.astype(bool)
    assert pad.any()
    for var in md.data_vars:
        if md[var].dtype.kind in "fc":
            assert np.all(np.isfinite(md[var].values)), var
    np.testing.assert_array_equal(md["f0"].values[pad], FMAX)
    assert set(md["label"].values[pad]) == {"none"}
    np.testing.assert_array_equal(md["nodal_circles"].values[pad], -1)
    for name in PROJECTIONS:
        values = md[name].transpose("n", "mode", ...).values
        assert not np.any(values[pad]), name


def test_modes_equal_those_of_the_solve_for_the_common_count(setup):
    """The modes of each n equal the first modes of a solve for the largest count (the basis
    every n held before), frequencies and every projection."""
    mesh, mats, md = setup
    common = md.sizes["mode"]
    for n in HARMONICS:
        count = int(md["below_fmax"].sel(n=n).values.sum())
        f, vecs = modes.solve_harmonic(mats, n, common)
        full = modes.project_harmonic(mesh, mats, n, vecs)
        np.testing.assert_allclose(md["f0"].sel(n=n).values[:count], f[:count], rtol=1e-12)
        for name in PROJECTIONS:
            stored = md[name].sel(n=n).values[_mode_slice(name, count)]
            expected = full[name][_mode_slice(name, count)]
            np.testing.assert_allclose(stored, expected, rtol=0,
                                       atol=1e-8 * np.abs(expected).max(), err_msg=name)


def test_padding_enters_no_model(setup):
    """Mobility models, Campbell branches and critical speeds use the modes of n only: those
    of the padded basis equal those of the basis cut to the modes of each n, and the padding's
    branches stay at f0 with MAC 0 and no critical speed."""
    _, _, md = setup
    speeds = [0.0, 250.0, 500.0]
    effects = ("gyroscopic", "centrifugal", "stress_stiffening")
    padded = rotation.natural_frequencies(md, speeds_kmh=speeds, effects=effects)
    crit = rotation.critical_speeds(md, effects=("gyroscopic", "centrifugal"),
                                    max_speed_kmh=40000.0, step_kmh=500.0)
    for n in (1, 2, 5):
        keep = rotation.active_modes(md, n)
        cut = md.isel(mode=keep, mode2=keep).sel(n=[n])
        alone = rotation.natural_frequencies(cut, speeds_kmh=speeds, effects=effects)
        for s in (n, -n):
            np.testing.assert_allclose(padded["f"].sel(n=s).values[keep],
                                       alone["f"].sel(n=s).values, rtol=1e-12)
            pad = np.setdiff1d(np.arange(md.sizes["mode"]), keep)
            np.testing.assert_array_equal(padded["f"].sel(n=s).values[pad],
                                          np.repeat(md["f0"].sel(n=n).values[pad, None], 3, 1))
            assert not np.any(padded["mac_to_nonrotating"].sel(n=s).values[pad])
        alone_crit = rotation.critical_speeds(cut, effects=("gyroscopic", "centrifugal"),
                                              max_speed_kmh=40000.0, step_kmh=500.0)
        np.testing.assert_array_equal(crit["critical_speed_kmh"].sel(n=n).values[keep],
                                      alone_crit["critical_speed_kmh"].values[0])
        assert not np.any(crit["critical_speed_found"].sel(n=n).values[pad])
    table = modes.frequency_table(md)
    assert len(table) == int(md["below_fmax"].values.sum())
    assert "none" not in set(table["label"])


def test_harmonic_with_fewer_dofs_than_the_common_count_is_padded():
    """A mesh so coarse that one harmonic has fewer dofs than another's mode count: that
    harmonic holds all its modes and padding (a solve for the common count was impossible)."""
    mesh = rectangle_mesh(0.0, 0.3, -0.02, 0.02, 2, 1, clamped=(), name="coarse_disc")
    mats = fe.assemble(mesh, STEEL)
    sizes = {n: modes.reduced_system(mats, n)[0].shape[0] for n in (0, 2)}
    assert sizes[2] < sizes[0]       # the axis removes more dofs at |n| >= 2
    md = modes.modal_basis(mesh, mats, harmonics=[0, 2], fmax=1e9)
    assert md.sizes["mode"] == sizes[0]
    np.testing.assert_array_equal(md["below_fmax"].values.sum(axis=1), [sizes[0], sizes[2]])
