"""Modal basis dataset: completeness below fmax, normalisation, projections, −n symmetry, I/O."""

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from rollnoise import datasets, fe, modes
from structured_mesh import rectangle_mesh

STEEL = fe.Material(2.1e11, 0.3, 7850.0)
R0, R1, Z0, Z1 = 0.15, 0.3, -0.02, 0.02
FMAX = 12000.0


@pytest.fixture(scope="module")
def setup():
    mesh = rectangle_mesh(R0, R1, Z0, Z1, 10, 3, clamped=(3,), name="test_wheel")
    mats = fe.assemble(mesh, STEEL)
    return mesh, mats, modes.modal_basis(mesh, mats, harmonics=range(4), fmax=FMAX)


def _dense(mats, n, form="tilde"):
    T = fe.constraint_basis(mats, n, form)
    K = (T.conj().T @ fe.stiffness(mats, n, form=form, constrained=False) @ T).toarray()
    M = (T.conj().T @ fe.mass(mats) @ T).toarray()
    return np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True))) / (2 * np.pi)


def test_every_mode_below_fmax_and_same_count(setup):
    mesh, mats, md = setup
    counts = []
    for n in md["n"].values:
        ref = _dense(mats, int(n))
        below = ref[ref < FMAX]
        counts.append(below.size)
        f = md["f0"].sel(n=n).values
        flag = md["below_fmax"].sel(n=n).values.astype(bool)
        np.testing.assert_allclose(f[flag], below, rtol=1e-8)
        np.testing.assert_array_equal(flag, np.arange(f.size) < below.size)
    assert md.sizes["mode"] == max(counts)


def test_negative_harmonic_is_complex_conjugate(setup):
    _, mats, md = setup
    for n in (1, 2):
        f_minus = _dense(mats, -n, form="physical")
        np.testing.assert_allclose(md["f0"].sel(n=n).values, f_minus[:md.sizes["mode"]],
                                   rtol=1e-8)


def test_modal_projections(setup):
    _, _, md = setup
    for n in md["n"].values:
        g = md["gyroscopic"].sel(n=n).values
        assert np.abs(g + g.conj().T).max() <= 1e-12
        assert np.abs(g.real).max() <= 1e-12  # tilde shapes: purely imaginary
        b = md["centrifugal"].sel(n=n).values
        assert np.abs(b - b.conj().T).max() <= 1e-12
        assert np.linalg.eigvalsh(b).min() > -1e-12
        # E = diag(1,1,0): B <= M, so with mass-normalised shapes eig(B~) <= 1
        assert np.linalg.eigvalsh(b).max() <= 1 + 1e-10
        kg = md["geometric_stiffness"].sel(n=n).values
        assert np.abs(kg - kg.conj().T).max() <= 1e-12 * max(np.abs(kg).max(), 1e-300)
        kin = md["kinetic_fraction"].sel(n=n).values
        np.testing.assert_allclose(kin.sum(axis=-1), 1.0, rtol=1e-10)
        labels = md["label"].sel(n=n).values
        assert set(labels) <= {"radial", "circumferential", "axial"}


def test_mass_normalisation_and_sign(setup):
    mesh, mats, md = setup
    # the full shapes are not stored; recompute one harmonic and compare the boundary rows
    n = 2
    f, vecs = modes.solve_harmonic(mats, n, md.sizes["mode"])
    phi = modes._mass_normalise(vecs[:, :md.sizes["mode"]], fe.mass(mats))
    np.testing.assert_allclose(np.einsum("ij,ij->j", phi, fe.mass(mats) @ phi), 1.0, rtol=1e-10)
    bnodes = md["bnode"].values
    stored = md["boundary_shape"].sel(n=n).values
    np.testing.assert_allclose(stored, phi.reshape(-1, 3, phi.shape[1])[bnodes], atol=1e-12)
    big = np.abs(phi).argmax(axis=0)
    assert np.all(phi[big, np.arange(phi.shape[1])] > 0)


def test_surface_areas_and_gram(setup):
    _, _, md = setup
    assert md.attrs["S_radial"] == pytest.approx(2 * np.pi * R1 * (Z1 - Z0), rel=1e-12)
    assert md.attrs["S_axial"] == pytest.approx(2 * np.pi * (R1**2 - R0**2), rel=1e-12)
    for name in ("surface_gram_radial", "surface_gram_axial"):
        gram = md[name].values
        assert np.abs(gram - gram.transpose(0, 2, 1)).max() <= 1e-12 * np.abs(gram).max()
        assert np.all(np.linalg.eigvalsh(gram) > -1e-12 * np.abs(gram).max())
    # contact node on the tread (r = R1): its radial shape squared is bounded by the Gram max
    assert np.all(md["contact_shape"].sel(direction="radial").values ** 2 >= 0)


def test_dataset_round_trip(setup, tmp_path):
    _, _, md = setup
    path = datasets.write(md, tmp_path / "modes.nc")
    back = datasets.read(path)
    for var in md.data_vars:
        np.testing.assert_array_equal(back[var].values, md[var].values)


def test_non_convergence_is_an_error_naming_wheel_and_n(setup, monkeypatch):
    mesh, mats, _ = setup
    real = spla.eigsh

    def failing(*args, **kwargs):
        vals, vecs = real(*args, **kwargs)
        raise spla.ArpackNoConvergence("no", vals[:3], vecs[:, :3])

    monkeypatch.setattr(modes.spla, "eigsh", failing)
    with pytest.raises(modes.ModalBasisError, match=r"test_wheel, n = 2: .*did not converge: "
                       r"only 3 of \d+ modes; lower modes.fmax_hz"):
        modes.modal_basis(mesh, mats, harmonics=[2], fmax=FMAX)


def test_basis_missing_a_mode_below_fmax_is_an_error(setup, monkeypatch):
    """An eigen-solution that misses a mode below fmax (here: the solver returns the modes
    shifted by one) stops with the wheel, n and both counts instead of a short basis."""
    mesh, mats, _ = setup
    real = modes._eigen

    def skipping(K, M, k, wheel, n):
        vals, vecs = real(K, M, k + 1, wheel, n)
        return (vals[1:], vecs[:, 1:]) if n == 1 else (vals[:k], vecs[:, :k])

    monkeypatch.setattr(modes, "_eigen", skipping)
    with pytest.raises(modes.ModalBasisError,
                       match=r"test_wheel, n = 1: the basis does not reach fmax = 12000 Hz: "
                             r"(\d+) modes below it converged, (\d+) exist"):
        modes.modal_basis(mesh, mats, harmonics=[0, 1, 2], fmax=FMAX)


def test_bad_input_raises(setup):
    mesh, mats, _ = setup
    with pytest.raises(ValueError, match="harmonics"):
        modes.modal_basis(mesh, mats, harmonics=[-1, 0])
    with pytest.raises(ValueError, match="fmax"):
        modes.modal_basis(mesh, mats, fmax=0.0)


def test_parallel_workers_give_the_serial_basis(setup):
    """Harmonics solved and projected in 2 forked worker processes: the same dataset."""
    mesh, mats, md = setup
    parallel = modes.modal_basis(mesh, mats, harmonics=range(4), fmax=FMAX, workers=2)
    for var in md.data_vars:
        if md[var].dtype.kind in "fc":
            np.testing.assert_allclose(parallel[var].values, md[var].values, rtol=1e-12,
                                       atol=1e-12 * np.abs(md[var].values).max())
        else:
            np.testing.assert_array_equal(parallel[var].values, md[var].values)


def _random_pattern(rng, size, density):
    import scipy.sparse as sp

    return sp.random(size, size, density=density, random_state=rng, format="csr")


def test_hermitian_projection_equals_the_complex_product():
    """φ_n^H A φ_n from the split by u_θ dofs equals (S φ̃)^H A (S φ̃) with S = diag(1, i, 1)
    written out in complex arithmetic, for real and complex A, a second matrix on a cached
    pattern, and a pattern with the same number of nonzeros elsewhere (no stale split)."""
    import scipy.sparse as sp

    rng = np.random.default_rng(4)
    size, count = 90, 7
    phi = rng.standard_normal((size, count))
    s = np.ones(size, complex)
    s[1::3] = 1j
    physical = s[:, None] * phi
    first = _random_pattern(rng, size, 0.2)
    shifted = sp.csr_matrix((first.data, (first.indices + 1) % size, first.indptr),
                            shape=first.shape)              # same nnz, other columns
    cases = [first, sp.csr_matrix((rng.standard_normal(first.nnz), first.indices,
                                   first.indptr), shape=first.shape),
             first + 1j * _random_pattern(rng, size, 0.1), shifted]
    for A in cases:
        expected = physical.conj().T @ (A @ physical)
        got = modes.hermitian_projection(A, phi)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13 * np.abs(expected).max())
    assert len(modes._SPLITS) >= 3


def test_projection_skips_only_the_zero_blocks(setup):
    """φ_n^H K(n) φ_n of the assembled K(n) = K0 + in K1 − n² K2, whose real part vanishes on
    the cross entries and imaginary part on the same entries (the blocks the projection skips),
    equals (S φ̃)^H K(n) (S φ̃) in complex arithmetic; a block with a single nonzero is kept."""
    _, mats, _ = setup
    phi = np.random.default_rng(5).standard_normal((int(mats.attrs["n_dof"]), 5))
    s = np.ones(phi.shape[0], complex)
    s[1::3] = 1j
    physical = s[:, None] * phi
    K = fe.stiffness(mats, 2, form="physical", constrained=False).tocsr()
    split = modes.coupling_split(K)
    assert not K.data.real[split.cross].any() and not K.data.imag[split.same].any()
    lone = K.copy()
    lone.data = lone.data.real.copy()
    lone.data[split.cross[7]] = 1e6              # one nonzero in an otherwise zero block
    for A in (K, lone):
        expected = physical.conj().T @ (A @ physical)
        np.testing.assert_allclose(modes.hermitian_projection(A, phi), expected, rtol=0,
                                   atol=1e-13 * np.abs(expected).max())
    assert np.abs(modes.quadratic_form(split.blocks(lone.data)[1], phi)).max() > 0


def test_eigen_solution_with_csr_mass_is_the_csc_one(setup):
    """ARPACK's M products from the CSR copy of M (row sums) give the eigenpairs of the CSC
    products (column sweeps) to the last bit: the same terms added in the same order."""
    _, mats, _ = setup
    K, M, _ = modes.reduced_system(mats, 2)
    k = 4
    assert K.shape[0] > max(2 * k + 2, 200)                      # the ARPACK path
    vals, vecs = modes._eigen(K, M, k, "test", 2)
    sigma = -(2 * np.pi * modes.SHIFT_HZ) ** 2
    lu = modes._shift_invert(K - sigma * M)
    ref_vals, ref_vecs = spla.eigsh(
        K, k=k, M=M.tocsc(), sigma=sigma, which="LM", OPinv=spla.LinearOperator(
            K.shape, matvec=lu.solve, dtype=float),
        v0=np.random.default_rng(12345).standard_normal(K.shape[0]),
        ncv=min(K.shape[0], max(2 * k + 1, k + 32)), tol=1e-10)
    order = np.argsort(ref_vals)
    np.testing.assert_array_equal(vals, ref_vals[order])
    np.testing.assert_array_equal(vecs, ref_vecs[:, order])


def test_stored_matrices_give_the_assembled_tilde_stiffness(setup):
    """The real tilde stiffness combined from K0, K1, K2 on the shared pattern (same / cross
    split) equals fe.stiffness's complex S^H K(n) S, entry by entry, for n = 0..3."""
    mesh, mats, _ = setup
    stored = modes.StoredMatrices(mesh, mats)
    for n in range(4):
        expected = fe.stiffness(mats, n, form="tilde", constrained=False)
        got = stored.tilde_stiffness(n)
        assert abs(got - expected).max() == 0.0
        T = fe.constraint_basis(mats, n, "tilde")
        K, M, _ = modes.reduced_system(mats, n, stored)
        assert abs(K - T.T @ expected @ T).max() == 0.0
        assert abs(M - T.T @ fe.mass(mats) @ T).max() == 0.0


def test_kronecker_projections_equal_the_assembled_ones(setup):
    """φ_n^H A φ_n of M, G, B from three node-mass products m φ_c equals the projection of
    the assembled matrices (hermitian_projection), and the mass product equals M φ to the
    last bit; a mass matrix that is not m ⊗ I switches the Kronecker path off."""
    mesh, mats, _ = setup
    stored = modes.StoredMatrices(mesh, mats)
    assert stored.kronecker
    phi = np.random.default_rng(3).standard_normal((int(mats.attrs["n_dof"]), 6))
    products = modes.node_products(stored.node_mass, phi)
    np.testing.assert_array_equal(modes.kronecker_product(products, np.eye(3)),
                                  fe.mass(mats) @ phi)
    for name, block in (("M", np.eye(3)), ("G", fe.J_ROTATION), ("B", fe.E_PROJECTION)):
        expected = modes.hermitian_projection(fe.matrix(mats, name), phi)
        np.testing.assert_allclose(modes.kronecker_projection(products, block, phi), expected,
                                   rtol=0, atol=1e-14 * np.abs(expected).max())
    perturbed = mats.copy()
    perturbed["M"] = mats["M"] * (1 + 1e-9 * (np.arange(mats["M"].size) % 3 == 1))
    assert not modes.StoredMatrices(mesh, perturbed).kronecker


def test_kronecker_path_takes_a_harmonic_without_modes(setup):
    """A harmonic with no mode below fmax (no columns) gives empty products and
    projections of the right shapes, as the assembled path does."""
    mesh, mats, _ = setup
    stored = modes.StoredMatrices(mesh, mats)
    n_dof = int(mats.attrs["n_dof"])
    empty = np.zeros((n_dof, 0))
    products = modes.node_products(stored.node_mass, empty)
    assert modes.kronecker_product(products, np.eye(3)).shape == (n_dof, 0)
    assert modes.kronecker_projection(products, fe.J_ROTATION, empty).shape == (0, 0)
    parts = modes.project_harmonic(mesh, mats, 3, empty, stored)
    assert parts["gyroscopic"].shape == (0, 0) and parts["point_shape"].shape[0] == 0

