"""BEM on the wheel meshes: boundary extraction, interior ring source, modal radiation resistance
and boundary-element convergence at 5 kHz."""

import importlib.util

import numpy as np
import pytest
import xarray as xr

from radiation_reference import quadratic_normals, ring_source_field, ring_source_power
from rollnoise import radiation as rad
from rollnoise.geometry import load_profile
from rollnoise.mesh import build_mesh

RHO, C = 1.2, 343.0


@pytest.fixture(scope="module")
def mesh():
    return build_mesh(load_profile("config/wheels/straight_web.yaml"), 0.01)


def synthetic_modes(mesh, n_values, fields):
    """A modes dataset (contract of docs/architecture.md) whose ũ are given functions of (r, z)."""
    bnode = np.unique(mesh["boundary_edges"].values)
    r, z = mesh["r"].values[bnode], mesh["z"].values[bnode]
    shape = np.zeros((len(n_values), bnode.size, 3, len(fields)))
    for j, (_, ur, uz) in enumerate(fields):
        shape[:, :, 0, j], shape[:, :, 2, j] = ur(r, z), uz(r, z)
    labels = np.array([[lab for lab, _, _ in fields]] * len(n_values))
    return xr.Dataset(
        {"boundary_shape": (("n", "bnode", "component", "mode"), shape),
         "label": (("n", "mode"), labels),
         "below_fmax": (("n", "mode"), np.ones(labels.shape, np.int8)),
         "f0": (("n", "mode"), np.ones(labels.shape))},
        coords={"n": list(n_values), "bnode": bnode})


SMOOTH_FIELDS = [("axial", lambda r, z: 0 * r, lambda r, z: ((r - 0.1) / 0.335) ** 2),
                 ("radial", lambda r, z: (r / 0.435) ** 4, lambda r, z: 0.1 * (r / 0.435) ** 4)]


def test_boundary_drops_axis_and_refines_to_six_per_wavelength():
    ws = build_mesh(load_profile("config/wheels/wheelset.yaml"), 0.02)
    names = ws["edge_tag"].attrs["flag_meanings"].split()
    assert np.any(ws["edge_tag"].values == names.index("axis"))  # the test needs axis edges
    bds = rad.boundary_from_mesh(ws, 5000.0)
    b = rad.as_boundary(bds)
    assert not np.any(np.all(b.r[b.elements] < 1e-12, axis=1))
    assert rad.element_lengths(b).max() <= C / 5000.0 / 6 * (1 + 1e-9)
    # closed outline that ends on the axis: the C identity gives values in (0, 1)
    ops = rad.integral_operators(b, b.r, b.z, np.arange(b.n_nodes), 0.0, 0)
    mid = b.elements[:, 1]
    np.testing.assert_allclose(ops.c_static[mid], 0.5, atol=1e-4)


def test_linear_displacement_interpolates_exactly_to_bem_nodes(mesh):
    ur = lambda r, z: 1 + 2 * r + 3 * z  # noqa: E731
    uz = lambda r, z: -1 + r - z  # noqa: E731
    modes = synthetic_modes(mesh, [0], [("axial", ur, uz)])
    bds = rad.boundary_from_mesh(mesh, 10000.0)  # refined: BEM nodes inside FE edges
    b = rad.as_boundary(bds)
    psi = rad.modal_normal_shapes(bds, modes)[0, ..., 0]
    X = b.coordinates()
    nr, nz = quadratic_normals(X)
    expected = ur(X[..., 0], X[..., 1]) * nr + uz(X[..., 0], X[..., 1]) * nz
    expected[rad.surface_mask(bds, rad.RIGID_TAGS)] = 0.0
    np.testing.assert_allclose(psi, expected, atol=1e-9)


def test_interior_ring_sources_on_wheel_mesh_at_rim_irregular_frequency(mesh):
    """2695 Hz is the first n = 0 interior eigenfrequency of this mesh's rim (docs/bem.md, CHIEF):
    the plain collocation matrix is near-singular there; with CHIEF rows the ring sources are
    reproduced, without them the rim source's power is visibly worse."""
    f = 2695.0
    k = 2 * np.pi * f / C
    # no merging of the rigid bore: the ring source puts q ≠ 0 there, which must be resolved
    b = rad.as_boundary(rad.boundary_from_mesh(mesh, f, rigid_max_length=0.0))
    plain = rad.RadiationProblem(b, f, chief_count=0)
    smallest = [np.linalg.svd(plain.system(freq, 0)[0][0], compute_uv=False)[-1]
                for freq in (2500.0, f)]
    assert smallest[1] < 1e-2 * smallest[0]  # an actual irregular frequency
    n_values = np.arange(11)
    sources = [(0.42, 0.07), (0.115, 0.0), (0.25, 0.073)]  # rim, hub, web (off mid-plane)
    fields = [ring_source_field(b.r, b.z, b.elements, s, k, n_values) for s in sources]
    v = np.stack([np.moveaxis(q, -1, 0) for _, q in fields], -1) / (-1j * k * RHO * C)
    res = rad.RadiationProblem(b, f).solve(f, n_values, v)
    w_exact = np.array([[ring_source_power(k, s[0], n) for s in sources] for n in n_values])
    for j, (source, (p, _)) in enumerate(zip(sources, fields, strict=True)):
        p_err = np.abs(res.pressure[..., j].T - p).max(0) / np.abs(p).max(0)
        assert p_err.max() < 3e-3, (source, p_err)
        assert np.abs(res.power[:, j] / w_exact[:, j] - 1).max() < 5e-4, source
    rim_plain = plain.solve(f, [0], v[:1, ..., :1]).power[0, 0] / w_exact[0, 0] - 1
    rim_chief = res.power[0, 0] / w_exact[0, 0] - 1
    assert abs(rim_plain) > 10 * abs(rim_chief)


def test_modal_resistance_is_hermitian_psd_and_matches_single_solve(mesh):
    modes = synthetic_modes(mesh, [0, 2, 10], SMOOTH_FIELDS)
    f = 800.0
    ds = rad.wheel_radiation(mesh, modes, [f])
    R = ds["radiation_resistance"].values[:, 0]  # (n, mode, mode2)
    for Rn in R:
        np.testing.assert_allclose(Rn, Rn.conj().T, rtol=0, atol=1e-12 * np.abs(Rn).max())
        assert np.linalg.eigvalsh(Rn).min() > -1e-9 * np.abs(Rn).max()
    # W = q^H R q equals the power of the combined velocity field solved on its own
    bds = rad.boundary_from_mesh(mesh, f)
    psi = rad.modal_normal_shapes(bds, modes)
    q = np.array([0.3 - 0.2j, 1.0 + 0.5j])
    for i, n in enumerate(modes["n"].values):
        w_single = rad.radiated_power(bds, int(n), f, psi[i] @ q)
        # rtol: the single solve uses fewer φ points (its n_max is n), a quadrature-level change
        np.testing.assert_allclose(np.real(q.conj() @ R[i] @ q), w_single, rtol=1e-5)
    assert ds["S_radial"] > 0 and ds["S_axial"] > ds["S_radial"]
    assert np.all(ds["sigma_radial"].values > 0) and np.all(ds["sigma_axial"].values > 0)


def _convergence_modes(mesh):
    if importlib.util.find_spec("rollnoise.modes") is None or importlib.util.find_spec(
            "rollnoise.fe") is None:
        return synthetic_modes(mesh, [0, 1, 2, 4, 6, 10], SMOOTH_FIELDS), "synthetic"
    from rollnoise import fe, modes

    mats = fe.assemble(mesh, fe.Material(2.1e11, 0.3, 7850.0))
    return modes.modal_basis(mesh, mats, [0, 1, 2, 4, 6, 10], fmax=8000.0), "fe"


@pytest.mark.slow
def test_doubling_element_density_changes_sigma_at_5khz_by_less_than_2_percent(mesh):
    modes, _ = _convergence_modes(mesh)
    base = rad.wheel_radiation(mesh, modes, [5000.0])
    fine = rad.wheel_radiation(mesh, modes, [5000.0], subdivide=2)
    assert fine["boundary_elements"].item() == 2 * base["boundary_elements"].item()
    for name in ("sigma_radial", "sigma_axial"):
        ok = np.isfinite(base[name].values)  # NaN: no mode below fmax for that n
        assert ok.sum() >= 5
        change = np.abs(fine[name].values[ok] / base[name].values[ok] - 1)
        assert change.max() < 0.02, (name, change)


def test_wheel_radial_band_low_frequency_slopes(mesh):
    """Radial tread motion of the wheel: σ_r,n ∝ (ka)^{2n+2} at the lowest bands (docs/bem.md)."""
    fields = [("radial", lambda r, z: 1 + 0 * r, lambda r, z: 0 * r)]
    modes = synthetic_modes(mesh, [0, 1, 2], fields)
    ds = rad.wheel_radiation(mesh, modes, [10.0, 20.0])
    s = ds["sigma_radial"].values
    slope = np.log2(s[:, 1] / s[:, 0])
    np.testing.assert_allclose(slope, [2.0, 4.0, 6.0], atol=0.1)


def test_efficiency_table_round_trip_and_errors(tmp_path):
    good = tmp_path / "sigma.csv"
    good.write_text("n,frequency_hz,sigma_radial,sigma_axial\n0,100,0.1,0.01\n0,1000,0.9,0.8\n"
                    "1,100,0.01,0.001\n1,1000,0.8,0.7\n")
    ds = rad.read_efficiency_table(good)
    assert ds["sigma_axial"].sel(n=1, frequency=1000.0) == 0.7
    assert list(ds["n"].values) == [0, 1]
    bad = tmp_path / "bad.csv"
    bad.write_text("n,frequency_hz,sigma_radial,sigma_axial\n0,100,x,0.01\n")
    with pytest.raises(ValueError, match="row 2, column 'sigma_radial'"):
        rad.read_efficiency_table(bad)
    ragged = tmp_path / "ragged.csv"
    ragged.write_text("n,frequency_hz,sigma_radial,sigma_axial\n0,100,0.1,0.1\n1,200,0.1,0.1\n")
    with pytest.raises(ValueError, match="same frequencies"):
        rad.read_efficiency_table(ragged)
    with pytest.raises(ValueError, match="radiation.table"):
        rad.read_efficiency_table(tmp_path / "missing.csv")


def test_bad_inputs_raise_one_clear_error(mesh):
    modes = synthetic_modes(mesh, [0], SMOOTH_FIELDS)
    with pytest.raises(ValueError, match="boundary_shape"):
        rad.wheel_radiation(mesh, modes.drop_vars("boundary_shape"), [100.0])
    with pytest.raises(ValueError, match="> 0 Hz"):
        rad.wheel_radiation(mesh, modes, [0.0])
    with pytest.raises(ValueError, match="boundary_edges"):
        rad.boundary_from_mesh(mesh.drop_vars("boundary_edges"))


def test_merged_rigid_bore_changes_sigma_by_less_than_half_a_percent(mesh):
    """Straight rigid runs (v = 0) merged into elements ≤ 5 cm vs. one element per FE edge."""
    ws = build_mesh(load_profile("config/wheels/wheelset.yaml"), 0.02)
    merged, full = (rad.boundary_from_mesh(ws, 1000.0, rigid_max_length=c) for c in (0.05, 0.0))
    rigid = rad.surface_mask(merged, rad.RIGID_TAGS)
    assert merged.sizes["bem_element"] < full.sizes["bem_element"]
    assert np.count_nonzero(~rigid) == np.count_nonzero(~rad.surface_mask(full, rad.RIGID_TAGS))
    assert rad.element_lengths(rad.as_boundary(merged))[rigid].max() <= 0.05 * (1 + 1e-9)
    modes = synthetic_modes(mesh, [0, 1, 4], SMOOTH_FIELDS)
    results = []
    for cap in (0.05, 0.0):
        bds = rad.boundary_from_mesh(mesh, 1000.0, rigid_max_length=cap)
        b = rad.as_boundary(bds)
        psi = rad.modal_normal_shapes(bds, modes)
        res = rad.RadiationProblem(b, 1000.0).solve(1000.0, [0, 1, 4], psi)
        results.append(res.power)
    np.testing.assert_allclose(results[0], results[1], rtol=5e-3)


@pytest.mark.parametrize("parts", [(1, 1j), (0, 1j), (1, 0)])
def test_contracted_operators_equal_element_local_ones(mesh, monkeypatch, parts):
    """The fast path (H assembled to nodes, G applied to q by real products of the kernel
    planes with the real and imaginary parts of q, the far pairs' grid with the other pairs set
    to zero in every row chunk, the 4-point and split-rule pairs added from their lists) equals
    the element-local operators, for complex, purely imaginary (the wheel's q = −ikρ0c0ψ) and
    real q; small row chunks make the chunks' φ point counts differ."""
    monkeypatch.setattr(rad.solver, "_ROW_CHUNK", 300_000)
    f = 3000.0
    b = rad.as_boundary(rad.boundary_from_mesh(mesh, f))
    problem = rad.RadiationProblem(b, f)
    rng = np.random.default_rng(0)
    orders = np.array([0, 3, 10])
    shape = (3, 3 * b.n_elements, 2)
    q = parts[0] * rng.standard_normal(shape) + parts[1] * rng.standard_normal(shape)
    A_fast, Gq = problem.system(f, 10, contract=(orders, q))
    A, B, _ = problem.system(f, 10)
    np.testing.assert_allclose(A_fast, A, rtol=0, atol=1e-12 * np.abs(A).max())
    for i, n in enumerate(orders):
        ref = -(B[n] @ q[i])
        np.testing.assert_allclose(Gq[i], ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("f", [3000.0, 2695.0])
def test_least_squares_by_lu_and_chief_correction_equals_lstsq(mesh, monkeypatch, f):
    """The least squares of the collocation and CHIEF rows by the LU factors of the square
    block and a c × c correction (solver.least_squares) equals LAPACK's least squares
    (``np.linalg.lstsq``, SVD) of the same BEM system, n = 0, 1, 10, at 3 kHz (LU route for
    all) and at the rim's irregular frequency 2695 Hz, where the nearly singular blocks of
    n = 0 and 1 (condition numbers 3e4 and 2e3) take the Householder-QR route. Without the
    correction (the square solve alone) the solution is off by more than 1e-6."""
    b = rad.as_boundary(rad.boundary_from_mesh(mesh, f))
    problem = rad.RadiationProblem(b, f)
    n = b.n_nodes
    assert problem.chief_r.size > 0
    rng = np.random.default_rng(1)
    q = 1j * rng.standard_normal((11, 3 * b.n_elements, 4))
    A, Gq = problem.system(f, 10, contract=(np.arange(11), q))
    qr_route, calls = rad.solver._least_squares_qr, []
    monkeypatch.setattr(rad.solver, "_least_squares_qr",
                        lambda A, b, n: calls.append(order) or qr_route(A, b, n))
    for order in (0, 1, 10):
        ref = np.linalg.lstsq(A[order], -Gq[order], rcond=None)[0]
        scale = np.abs(ref).max()
        x = rad.solver.least_squares(A[order], -Gq[order], n)
        np.testing.assert_allclose(x, ref, rtol=0, atol=1e-13 * scale)
        square = np.linalg.solve(A[order][:n], -Gq[order][:n])
        assert np.abs(square - ref).max() > 1e-6 * scale
    assert calls == ([] if f == 3000.0 else [0, 1])
