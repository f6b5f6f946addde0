"""Wheel response in bands (eqs. 31-35) and sound power (eq. 36): conservation, limits, scaling."""

import numpy as np
import pytest
import xarray as xr

from ring_modes import ring_modes, ring_parameters
from rollnoise import bands, quadrature
from rollnoise import interaction as ia
from rollnoise import mobility as mb
from rollnoise import soundpower as sw
from test_interaction import _direct_modal_velocity

DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}
RNG = np.random.default_rng(3)
FREQ = np.arange(20.0, 3000.0, 0.5)           # a short grid for speed; the kernel is the same
N_MAX = 4


def _with_outputs(modes):
    """The ring Dataset with the response-stage variables of the modes contract: a radial
    'surface' (the contact radial shape) and an axial one (axial shape plus a radial part)."""
    phi = modes["contact_shape"].transpose("n", "mode", "direction").values
    r, z = phi[..., 0], phi[..., 1]
    modes = modes.copy()
    modes["surface_gram_radial"] = (("n", "mode", "mode2"), r[:, :, None] * r[:, None, :],
                                    {"units": "kg-1", "long_name": "Gram"})
    modes["surface_gram_axial"] = (("n", "mode", "mode2"),
                                   z[:, :, None] * z[:, None, :]
                                   + 0.25 * r[:, :, None] * r[:, None, :],
                                   {"units": "kg-1", "long_name": "Gram"})
    ps = np.zeros(phi.shape[:2] + (2, 3), complex)
    ps[:, :, 0, 0] = r
    ps[:, :, 1, 2] = z
    modes["point_shape"] = (("n", "mode", "point", "component"), ps,
                            {"units": "kg-1/2", "long_name": "point shapes"})
    modes = modes.assign_coords(point=["contact", "web_centre"])
    modes.attrs.update(S_radial=0.2, S_axial=0.6)
    return modes


@pytest.fixture(scope="module")
def ring():
    return _with_outputs(ring_modes(ring_parameters(coupling=0.3), n_max=N_MAX))


def _track(nf, seed=0):
    rng = np.random.default_rng(seed)
    w = 2 * np.pi * FREQ[:nf]
    y_r = np.zeros((nf, 2, 2), complex)
    y_r[:, 0, 0] = 1e-4 / (1 + 1j * w / 2000) * (1 + 0.2j)
    y_r[:, 1, 1] = 2e-4 / (1 + 1j * w / 1000) * (1 + 0.3j)
    y_r[:, 0, 1] = y_r[:, 1, 0] = 0.2 * np.sqrt(y_r[:, 0, 0] * y_r[:, 1, 1])
    y_c = np.zeros((nf, 2, 2), complex)
    y_c[:, 0, 0] = 1j * w / 1.1e9
    y_c[:, 1, 1] = 1j * w / 0.9e9 + 1 / (1e5 * (1 + rng.uniform()))
    return y_r, y_c


def _bands_covering(freq, edges):
    step = freq[1] - freq[0]
    edges = np.asarray(edges, float)
    edges[-1] = max(edges[-1], freq[-1] + step / 2)
    return {"lower": edges[:-1], "upper": edges[1:], "nominal": np.sqrt(
        np.maximum(edges[:-1], 1) * edges[1:]), "centre": np.sqrt(np.maximum(edges[:-1], 1)
                                                                  * edges[1:])}


def _narrowband_reference(modes, mob, speed, model, freq, y_r, y_c, density, modes_of=None):
    """Σ_f Δf × (eqs. 32-35 density) from direct eq. 27 solves, per (n, component), and the
    contact forces from an independent 2x2 solve. ``modes_of(|n|)``: the modes of that n
    (default: all of ``modes``)."""
    step = freq[1] - freq[0]
    y_w = mb.sample(mob.sel(model=[model]), freq).values[0]
    rhs = np.stack([2j * np.pi * freq, 0 * freq], axis=-1)
    f = np.linalg.solve(y_w + y_r + y_c, rhs[..., None])[..., 0]
    total = np.zeros((N_MAX + 1, 2))
    for na in range(N_MAX + 1):
        m_n = modes if modes_of is None else modes_of(na)
        vel = {s: _direct_modal_velocity(m_n, speed, model, s * na, freq, -f)
               for s in ((1, -1) if na else (1,))}
        grams = [m_n[f"surface_gram_{c}"].sel(n=na).values for c in ("radial", "axial")]
        for c, gram in enumerate(grams):
            def quad(v, gram=gram):
                return np.einsum("fi,ij,fj->f", v.conj(), gram, v).real
            if model == "nonrotating" and na:
                nb = 0.5 * quad(vel[1] + vel[-1])                     # eq. (35)
            else:
                nb = sum(quad(v) for v in vel.values())               # eqs. (32), (33)
            total[na, c] = np.sum(nb * density) * step
    return total, np.sum(np.abs(f) ** 2 * density[:, None], axis=0) * step


@pytest.mark.parametrize("model", ["nonrotating", "eulerian", "moving_load_rotating_frame"])
def test_band_sum_equals_narrowband_integral(ring, model):
    """Energy conservation of the band integration (incl. the frame shift), and the kernel
    against direct eq. 27 solves: Σ_bands = Σ_f density Δf to 1e-10."""
    speed = 200.0
    freq = FREQ[:2000]
    y_r, y_c = _track(freq.size)
    density = RNG.uniform(0.5, 2.0, freq.size) * 1e-12
    mob = mb.wheel_mobility(ring, speed, models=[model], damping=DAMPING)
    band_set = _bands_covering(freq, [0.0, 31.0, 95.3, 400.0, 777.7, 1500.0])
    res = ia.response_bands(mob, ring, freq, y_r, y_c, density, chunk=333, band_set=band_set)
    ref, ref_force = _narrowband_reference(ring, mob, speed, model, freq, y_r, y_c, density)
    got = res["mean_square_velocity"].sel(model=model).sum("band").values
    np.testing.assert_allclose(got, ref, rtol=1e-10)
    np.testing.assert_allclose(res["contact_force"].sel(model=model).sum("band").values,
                               ref_force, rtol=1e-10)


def test_modes_above_fmax_leave_the_response(ring):
    """With the third mode of n >= 2 flagged above fmax, the band sums equal the narrowband
    reference built on the Dataset without that mode (mobility and surface Grams truncated
    alike)."""
    flagged = ring.copy(deep=True)
    below = np.ones((ring.sizes["n"], ring.sizes["mode"]), np.int8)
    below[2:, 2] = 0
    flagged["below_fmax"] = (("n", "mode"), below)
    reduced = ring.isel(mode=[0, 1], mode2=[0, 1])
    speed, model = 200.0, "eulerian"
    freq = FREQ[:2000]
    y_r, y_c = _track(freq.size)
    density = RNG.uniform(0.5, 2.0, freq.size) * 1e-12
    mob = mb.wheel_mobility(flagged, speed, models=[model], damping=DAMPING)
    band_set = _bands_covering(freq, [0.0, 95.3, 777.7, 1500.0])
    res = ia.response_bands(mob, flagged, freq, y_r, y_c, density, band_set=band_set)
    ref, _ = _narrowband_reference(flagged, mob, speed, model, freq, y_r, y_c, density,
                                   modes_of=lambda na: flagged if na < 2 else reduced)
    got = res["mean_square_velocity"].sel(model=model).sum("band").values
    np.testing.assert_allclose(got, ref, rtol=1e-10)


def _radiation(n_max, centres, sigma_r=None, sigma_z=None):
    nb = len(centres)
    sr = RNG.uniform(0.1, 1.0, (n_max + 1, nb)) if sigma_r is None else sigma_r
    sz = RNG.uniform(0.1, 1.0, (n_max + 1, nb)) if sigma_z is None else sigma_z
    return xr.Dataset({"sigma_radial": (("n", "frequency"), sr),
                       "sigma_axial": (("n", "frequency"), sz)},
                      coords={"n": np.arange(n_max + 1), "frequency": centres})


def _responses(ring, speed, density, freq, models=mb.MODELS, keep_modal=False):
    y_r, y_c = _track(freq.size)
    mob = mb.wheel_mobility(ring, speed, models=models, damping=DAMPING)
    band_set = ia.analysis_bands(freq)
    return ia.response_bands(mob, ring, freq, y_r, y_c, density, chunk=2500,
                             keep_modal=keep_modal, band_set=band_set)


FREQ_PARAMS = {"min_hz": float(FREQ[0]), "max_hz": float(FREQ[-1]), "step_hz": 0.5}


def test_zero_speed_every_model_equals_nonrotating(ring):
    resp = _responses(ring, 1e-4, None, FREQ)
    rad = _radiation(N_MAX, resp["band_centre"].values)
    ds = sw.swl_dataset([resp], rad, {"model": "efficiency"}, FREQ_PARAMS)
    swl = ds["swl_band"].isel(speed_kmh=0)
    for model in mb.MODELS:
        assert np.abs(swl.sel(model=model) - swl.sel(model="nonrotating")).max() < 0.01, model


def test_doubling_roughness_adds_6_02_db_in_every_band(ring):
    density = RNG.uniform(0.5, 2.0, FREQ.size) * 1e-12
    r1 = _responses(ring, 300.0, density, FREQ)
    r2 = _responses(ring, 300.0, 4 * density, FREQ)
    rad = _radiation(N_MAX, r1["band_centre"].values)
    d = [sw.swl_dataset([r], rad, {"model": "efficiency"}, FREQ_PARAMS) for r in (r1, r2)]
    diff = (d[1]["swl_band"] - d[0]["swl_band"]).values
    np.testing.assert_allclose(diff, 20 * np.log10(2), atol=1e-9)
    np.testing.assert_allclose(d[1]["lwa"] - d[0]["lwa"], 20 * np.log10(2), atol=1e-9)


def test_unit_roughness_times_spectrum_equals_full(ring):
    """With a roughness density constant over each band, results = unit-roughness results ×
    density (inertial-frame models; the rotating-frame model moves energy between bands)."""
    b = ia.analysis_bands(FREQ)
    level = RNG.uniform(1e-13, 1e-11, b["lower"].size)
    density = level[np.clip(np.searchsorted(b["upper"], FREQ), 0, level.size - 1)]
    step = FREQ[1] - FREQ[0]
    straddle = np.any((b["lower"][None, :] > FREQ[:, None] - step / 2)
                      & (b["lower"][None, :] < FREQ[:, None] + step / 2), axis=1)
    unit = np.where(straddle, 0.0, 1.0)            # bins split by a band edge: left out
    r_full = _responses(ring, 120.0, density * unit, FREQ)
    r_unit = _responses(ring, 120.0, unit, FREQ)
    lv = xr.DataArray(level, dims="band")
    inertial = [m for m in mb.MODELS if m != "moving_load_rotating_frame"]
    for name in ("mean_square_velocity", "point_mean_square_velocity", "contact_force"):
        models = inertial if name != "contact_force" else list(mb.MODELS)
        full = r_full[name].sel(model=models)
        np.testing.assert_allclose(full.values, (r_unit[name].sel(model=models) * lv)
                                   .transpose(*full.dims).values, rtol=1e-10, atol=0)
    # the stored transfer is the result for G_r = 1 m2/Hz everywhere
    r_one = _responses(ring, 120.0, None, FREQ)
    for name in ("mean_square_velocity", "point_mean_square_velocity", "contact_force"):
        np.testing.assert_allclose(r_full[f"{name}_transfer"].values, r_one[name].values,
                                   rtol=1e-12)


def test_modal_radiation_equals_eq36_when_r_is_the_gram_form(ring):
    """R_n = ρ0c0σS(Γ_r + Γ_a)/2 with σ_r = σ_z, S_r = S_z turns the modal power into eq. 36."""
    resp = _responses(ring, 200.0, RNG.uniform(0.5, 2, FREQ.size) * 1e-12, FREQ,
                      keep_modal=True)
    centres = resp["band_centre"].values
    sigma = RNG.uniform(0.1, 1.0, (N_MAX + 1, centres.size))
    rad = _radiation(N_MAX, centres, sigma, sigma)
    area = 0.4
    gram = (ring["surface_gram_radial"] + ring["surface_gram_axial"]).values
    res = 1.2 * 343 * area * sigma[:, :, None, None] * gram[:, None] / 2
    rad["radiation_resistance"] = (("n", "frequency", "mode", "mode2"), res.astype(complex))
    eff = sw.swl_dataset([resp], rad, {"model": "efficiency"}, FREQ_PARAMS,
                         areas={"radial": area, "axial": area})
    mod = sw.swl_dataset([resp], rad, {"model": "modal"}, FREQ_PARAMS)
    np.testing.assert_allclose(mod["sound_power"].sum("component").values,
                               eff["sound_power"].sum("component").values, rtol=1e-10)


def test_modal_cross_spectra_hold_the_modes_below_fmax_and_give_the_mean_squares(ring):
    """With the third mode of n >= 2 above fmax, the packed cross-spectra hold the upper
    triangle of the modes each n keeps; completed to Hermitian matrices
    (:func:`ia.cross_spectrum_matrices`) they give ⟨v²⟩ = tr(Γ M) of every model, n, band
    and component, and with R_n the Gram form the modal power equals eq. (36)."""
    flagged = ring.copy(deep=True)
    below = np.ones((ring.sizes["n"], ring.sizes["mode"]), np.int8)
    below[2:, 2] = 0
    flagged["below_fmax"] = (("n", "mode"), below)
    resp = _responses(flagged, 200.0, RNG.uniform(0.5, 2, FREQ.size) * 1e-12, FREQ,
                      keep_modal=True)
    packed = resp["modal_velocity_cross_spectrum"]
    pairs = {(int(n), int(i), int(j)) for n, i, j in zip(
        packed["pair_n"].values, packed["pair_mode"].values, packed["pair_mode2"].values,
        strict=True)}
    kept = {na: np.flatnonzero(below[na]) for na in range(N_MAX + 1)}
    assert pairs == {(na, i, j) for na, keep in kept.items() for i in keep for j in keep
                     if i <= j}
    m = ia.cross_spectrum_matrices(resp)
    np.testing.assert_array_equal(m.values, np.conj(m.values.swapaxes(-1, -2)))
    assert np.all(m.sel(n=[2, 3, 4], mode=2).values == 0)
    # the power from the packed pairs, for any R (here neither Hermitian nor symmetric)
    centres = resp["band_centre"].values
    shape = (N_MAX + 1, centres.size, ring.sizes["mode"], ring.sizes["mode"])
    r_any = xr.DataArray(RNG.standard_normal(shape) + 1j * RNG.standard_normal(shape),
                         dims=("n", "band", "mode", "mode2"))
    power = sw.modal_power(packed, r_any, resp["n"].values)
    np.testing.assert_allclose(power.sel(component="total").transpose("model", "n", "band"),
                               2 * np.einsum("nbij,knbji->knb", r_any.values, m.values).real,
                               rtol=1e-12)
    for c in ia.COMPONENTS:
        gram = flagged[f"surface_gram_{c}"].transpose("n", "mode", "mode2").values
        trace = np.einsum("nij,knbji->knb", gram, m.values).real
        got = resp["mean_square_velocity"].sel(component=c).transpose("model", "n", "band")
        np.testing.assert_allclose(trace, got.values, rtol=1e-9,
                                   atol=1e-12 * float(got.max()))
    sigma = RNG.uniform(0.1, 1.0, (N_MAX + 1, centres.size))
    rad = _radiation(N_MAX, centres, sigma, sigma)
    gram = (flagged["surface_gram_radial"] + flagged["surface_gram_axial"]).values
    rad["radiation_resistance"] = (("n", "frequency", "mode", "mode2"),
                                   (1.2 * 343 * 0.4 * sigma[:, :, None, None] * gram[:, None]
                                    / 2).astype(complex))
    eff = sw.swl_dataset([resp], rad, {"model": "efficiency"}, FREQ_PARAMS,
                         areas={"radial": 0.4, "axial": 0.4})
    mod = sw.swl_dataset([resp], rad, {"model": "modal"}, FREQ_PARAMS)
    np.testing.assert_allclose(mod["sound_power"].sum("component").values,
                               eff["sound_power"].sum("component").values, rtol=1e-10)


def test_tiny_study_outputs_finite(ring):
    speeds = [80.0, 350.0]
    density = np.full(FREQ.size, 1e-12)
    resp = [_responses(ring, v, density, FREQ) for v in speeds]
    rad = _radiation(N_MAX, resp[0]["band_centre"].values)
    ds = sw.swl_dataset(resp, rad, {"model": "efficiency"}, FREQ_PARAMS, wheel="ring")
    for r in resp:
        for v in r.data_vars:
            assert np.all(np.isfinite(r[v].values)), v
    for v in ("sound_power", "swl_band", "lwa", "lwa_difference"):
        inside = ds[v].sel(band=ds["band"][ds["band_in_overall"] > 0]) if "band" in ds[v].dims \
            else ds[v]
        assert np.all(np.isfinite(inside.values)), v
    study = sw.study_dataset({"ring": ds, "ring2": ds})
    assert sw.overall_table(study).shape[0] == 2 * len(mb.MODELS) * len(speeds)
    diff = sw.difference_table(study)
    assert np.allclose(diff.loc[diff.model == "eulerian", "difference_dB"], 0)


def test_a_weighted_overall_of_a_flat_spectrum():
    """Independent check of LWA: equal band power P → 10 log10(P Σ 10^(A_b/10)/1e-12)."""
    b = bands.third_octave_bands(10, 10000)
    power = xr.DataArray(np.full(b["centre"].size, 1e-6), dims="band")
    a = np.array([-70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1,
                  -16.1, -13.4, -10.9, -8.6, -6.6, -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2,
                  1.3, 1.2, 1.0, 0.5, -0.1, -1.1, -2.5])     # IEC 61672-1 table, 10 Hz..10 kHz
    # the uniform grid 10 Hz..10 kHz covers neither end band whole: both are left out
    grid = quadrature.uniform_quadrature(10.0, 10000.0, 0.1)
    include = grid.bands_covered(b["lower"], b["upper"])
    assert include.sum() == b["centre"].size - 2 and not include[0] and not include[-1]
    expected = 10 * np.log10(1e-6 * np.sum(10 ** (a[1:-1] / 10)) / 1e-12)
    assert abs(float(sw.a_weighted_overall(power, b["centre"], include)) - expected) < 0.02
    # the adaptive rule covers every band whole
    span, _ = quadrature.analysis_range({"min_hz": 10.0, "max_hz": 10000.0})
    whole = quadrature.Quadrature(np.array([span.mean()]), np.array([np.ptp(span)]), "adaptive",
                                  *span).bands_covered(b["lower"], b["upper"])
    expected = 10 * np.log10(1e-6 * np.sum(10 ** (a / 10)) / 1e-12)
    assert whole.all()
    assert abs(float(sw.a_weighted_overall(power, b["centre"], whole)) - expected) < 0.02


def test_figures_and_report_of_a_tiny_study(ring, tmp_path):
    """Every figure function and the report run on a small study (missing speeds/wheels are
    skipped with a note, not an error)."""
    import matplotlib

    matplotlib.use("Agg")
    from rollnoise.plots import swl as plots_swl
    from rollnoise.reports import results as results_report

    density = np.full(FREQ.size, 1e-12)
    resp = {v: _responses(ring, v, density, FREQ) for v in (80.0, 350.0)}
    rad = _radiation(N_MAX, resp[80.0]["band_centre"].values)
    ds = sw.swl_dataset(list(resp.values()), rad, {"model": "efficiency"}, FREQ_PARAMS)
    study = sw.study_dataset({"straight_web": ds})
    figures = [plots_swl.plot_swl_spectra(study), plots_swl.plot_swl_difference_bands(study),
               plots_swl.plot_overall_difference_vs_speed(study),
               plots_swl.plot_wheel_vs_wheelset(study),
               plots_swl.plot_wheel_vs_wheelset_overall(study),
               plots_swl.plot_frames_velocity(resp), plots_swl.plot_frames_overall(study),
               plots_swl.plot_contact_forces(resp[350.0]),
               plots_swl.plot_swl_per_harmonic(study)]
    for k, fig in enumerate(figures):
        fig.savefig(tmp_path / f"{k}.png", dpi=40)
        assert (tmp_path / f"{k}.png").stat().st_size > 1000
    text = results_report.results_markdown(study, "tiny")
    assert "Overall LWA differences to Eulerian" in text
    assert "| straight_web | non-rotating |" in text
    assert "Not computed" in text                      # no wheelset in this study


@pytest.mark.parametrize("model", ["nonrotating", "moving_load"])
def test_second_order_pairs_match_first_order_kernel(ring, model, monkeypatch):
    """Uncoupled modes (eqs. 28, 29) are evaluated as one second-order kernel per mode; the
    result equals the plain pole–residue kernel (pairing disabled) and the mixed one (pairing
    refused for n = 0 only, as on the wheelset whose degenerate n = 0 modes do not pair)."""
    freq = FREQ[:3000]
    y_r, y_c = _track(freq.size)
    density = RNG.uniform(0.5, 2.0, freq.size) * 1e-12
    mob = mb.wheel_mobility(ring, 300.0, models=[model], damping=DAMPING)
    sel = mob.sel(model=model, n=2)
    k = int(sel["pole_count"])
    pairs = ia.second_order_pairs(sel["poles"].values[:k], sel["modal_residue"].values[:k],
                                  sel["force_residue"].values[:k],
                                  sel["contact_residue"].values[:k].reshape(-1, 4))
    assert pairs is not None and pairs[0].size == k // 2
    eul = mb.wheel_mobility(ring, 300.0, models=["eulerian"], damping=DAMPING).sel(
        model="eulerian", n=2)
    assert ia.second_order_pairs(eul["poles"].values, eul["modal_residue"].values,
                                 eul["force_residue"].values,
                                 eul["contact_residue"].values.reshape(-1, 4)) is None
    runs = {}
    original = ia.second_order_pairs
    for name, rule in (("paired", original), ("mixed", lambda p, *a: None if (
            np.isclose(np.abs(p).min(), np.abs(mob["poles"].sel(model=model, n=0).values)
                       .min())) else original(p, *a)), ("plain", lambda *a: None)):
        monkeypatch.setattr(ia, "second_order_pairs", rule)
        runs[name] = ia.response_bands(mob, ring, freq, y_r, y_c, density)
    for name in ("mixed", "plain"):
        for var in ("mean_square_velocity", "point_mean_square_velocity", "contact_force"):
            np.testing.assert_allclose(runs[name][var].values, runs["paired"][var].values,
                                       rtol=1e-10, atol=0, err_msg=f"{name} {var}")


def test_rail_integrated_velocity_is_omega_squared_times_the_force_spectrum(ring):
    """With ∫|α|²dx = 1 m³/N² at every node the rail's band ∫⟨v²⟩dx is the band integral of
    ω²|F|²G_r: between ω² at the band's edges times the band mean-square contact force; with
    a spatial integral of the form c f⁻² it is exactly (2π)² c times the force."""
    density = RNG.uniform(0.5, 2.0, FREQ.size) * 1e-12
    y_r, y_c = _track(FREQ.size)
    mob = mb.wheel_mobility(ring, 200.0, damping=DAMPING)
    band_set = ia.analysis_bands(FREQ)

    def run(integral):
        return ia.response_bands(mob, ring, FREQ, y_r, y_c, density, band_set=band_set,
                                 rail_integral=np.stack([integral, integral], axis=1))

    unit = run(np.ones(FREQ.size))
    rail, force = unit["rail_integrated_mean_square_velocity"], unit["contact_force"]
    lower = (2 * np.pi * np.maximum(unit["band_lower"], FREQ[0])) ** 2
    upper = (2 * np.pi * np.minimum(unit["band_upper"], FREQ[-1])) ** 2
    live = force > 1e-30 * force.max()
    assert bool(((rail >= 0.999 * lower * force) & (rail <= 1.001 * upper * force))
                .where(live, True).all())
    exact = run(3.0 / FREQ**2)["rail_integrated_mean_square_velocity"]
    np.testing.assert_allclose(exact, (2 * np.pi) ** 2 * 3.0 * force, rtol=1e-12)
