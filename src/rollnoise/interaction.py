"""Wheel/rail interaction and wheel response to roughness (paper eqs. 30–35, §3, §5.3).

Contact forces (eq. 30), per unit roughness amplitude R and per frequency,

    f_c = [Y_w + Y_r + Y_c]⁻¹ {iωR, 0}ᵀ,

with the 2×2 (vertical, lateral) wheel (rigid body included), rail and contact mobilities. The
wheel's modal velocity amplitudes of signed harmonic n follow from the pole–residue model of
:mod:`rollnoise.mobility` (eq. 31 in modal form):

    q̇_n(ω) = iω_v Σ_k r_k (l_k · f_c) / (iω − λ_k),      ω_v = ω + offset_n,

(``velocity_frequency_offset`` = nΩ for ``moving_load_rotating_frame``, whose harmonic-n response
is also *assigned* to the wheel-frame frequency ω_v, §5.3; 0 otherwise).

Sign conventions. All 2×2 matrices are in one set of global axes: *vertical* positive downwards
(= the wheel's radial outward direction at the contact, ``mobility`` direction ``radial``) and
*lateral* positive along the wheel's +z (``axial``; away from the wheelset centre, i.e. towards
the field side, for our profiles). f_c is the force the wheel exerts on the rail; the rail gets
+f_c, the wheel −f_c, and compatibility of the velocities (wheel − rail − contact deformation =
roughness velocity) gives eq. (30) with the plain sum of the three matrices, because a driving-
point or cross mobility is unchanged when force and response are flipped together. The wheel's
cross terms (modal and rigid body, ``mobility.rigid_body_inverse_mass``) are derived in these
axes. The rail's cross term is the scaled geometric average c√(Y_v Y_l) of
:mod:`rollnoise.track`, whose sign is not defined by that model: we assume it is given in the
same axes (``rail_cross_sign = +1``); −1 flips it (the lateral axis of the rail reversed).
The overall sign of f_c (and of the wheel force) is irrelevant for mean squares.

Mean squares (time and space averages, eqs. 32–35). With the roughness spectral density G_r(f)
(m²/Hz, a mean square per Hz, so |R|² → 2 G_r df), the normal velocity of a radiating surface
with Gram matrix Γ (modes.surface_gram_*: (1/S)∫ψ_iψ_j dS) has the mean-square density

    n = 0:                 G_r q̇₀ᴴ Γ q̇₀                           (eq. 32)
    rotating models:       G_r (q̇₊ₙᴴ Γ q̇₊ₙ + q̇₋ₙᴴ Γ q̇₋ₙ)            (eq. 33, as meant)
    ``nonrotating``:       G_r ½ (q̇₊ₙ + q̇₋ₙ)ᴴ Γ (q̇₊ₙ + q̇₋ₙ)          (eq. 35)

per unit roughness amplitude q̇. (Eq. 32's |v|²/2 with |R|² = 2G_r df.) The ±n modal amplitudes
are both relative to the same real normal shapes ψ (tilde form: ũ_r, ũ_z are equal for ±n), so
the coherent sum is a sum of modal amplitudes. Point values use the physical shape φ_p
(modes.point_shape, conj for −n) instead of Γ: G_r |φ_pᵀ q̇|².

Kernel. Per model group (models with identical poles and residues share it), batched over all
signed harmonics: the Cauchy matrix P = 1/(iω − λ_k) of every distinct pole (each n with its
own poles: the modes below fmax; uncoupled modes in the second-order pair form) gives the wheel
mobility and eq. (30); the modal weights c = P ∘ (F lᵀ) times the residues projected once
through the joint factor of the two surface Gram matrices and the two point shapes
(:func:`joint_gram_factor`: one projection serves the radial and the axial quadratic form)
give Q = c @ (r Φ) per harmonic. The nodes are taken in windows of consecutive nodes (the rule
is sorted). A pole whose kernel is singular outside the Bernstein ellipse of parameter ρ about
a window (``FAR_RHO``; most poles, for most windows) is a smooth function of ω there: its
contributions Σ_far P_k C_k to the mobility and H_tj = Σ_far P_k l_kj (r Φ)_k to each term's
transfer are evaluated at ``FAR_ORDER`` = p Chebyshev points of the window and interpolated to
its nodes (error ~ ρ^−p: ≤ 1e-11 relative in the band results of the real wheels), so that
Q_t = Σ_j (F iω)_j H_tj + the near poles' c @ (r Φ); where that costs more than evaluating
every pole (few poles or columns), and with ``keep_modal``, every pole is evaluated at every
node. The mean squares are weighted sums of |Q|² (one sparse product for all terms), integrated
into bands by the sparse energy-conserving weights of :mod:`rollnoise.bands` (the
rotating-frame model's shifted bands of every harmonic at once). With ``keep_modal`` the band
cross-spectral matrices of q̇ (for the modal radiation resistance) are accumulated as well.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

from rollnoise import bands, contact, mobility, quadrature, rail, rotation, roughness, track

COMPONENTS = ("radial", "axial")
POINTS = ("contact", "web_centre")
#: the component of each output point (Fig 11: radial at the contact, axial at the web centre)
POINT_COMPONENT = {"contact": "radial", "web_centre": "axial"}
COHERENT_MODELS = ("nonrotating",)


# ----------------------------------------------------------------------------- eq. (30)
def rail_in_wheel_axes(y_rail: np.ndarray, cross_sign: float = 1.0) -> np.ndarray:
    """Rail mobility (freq, 2, 2) in the global (vertical down, lateral +z) axes (module doc)."""
    if cross_sign not in (1.0, -1.0, 1, -1):
        raise ValueError(f"rail_cross_sign must be +1 or -1, got {cross_sign}")
    out = np.array(y_rail, dtype=complex, copy=True)
    out[:, 0, 1] *= cross_sign
    out[:, 1, 0] *= cross_sign
    return out


def contact_forces(frequency, y_wheel, y_rail, y_contact, roughness_amplitude=1.0):
    """Contact forces f_c (…, freq, 2) of eq. (30): [Y_w + Y_r + Y_c] f_c = {iωR, 0}ᵀ.

    ``y_wheel`` (…, freq, 2, 2) may carry leading dims (e.g. model); ``y_rail`` and
    ``y_contact`` are (freq, 2, 2). Solved in closed form (2×2 adjugate), per unit R by default.
    """
    iw = 2j * np.pi * np.asarray(frequency, dtype=float)
    y = np.asarray(y_wheel) + np.asarray(y_rail) + np.asarray(y_contact)
    det = y[..., 0, 0] * y[..., 1, 1] - y[..., 0, 1] * y[..., 1, 0]
    rhs = iw * roughness_amplitude / det
    return np.stack([y[..., 1, 1] * rhs, -y[..., 1, 0] * rhs], axis=-1)


def blocked_wheel_forces(frequency, y_rail, y_contact, roughness_amplitude=1.0):
    """Eq. (30) with Y_w = 0 (a rigid, fixed wheel): f_c = [Y_r + Y_c]⁻¹ {iωR, 0}ᵀ."""
    return contact_forces(frequency, np.zeros_like(np.asarray(y_rail)), y_rail, y_contact,
                          roughness_amplitude)


# ----------------------------------------------------------------------------- inputs
def joint_gram_factor(gram_radial: np.ndarray, gram_axial: np.ndarray,
                      rtol: float = 1e-13) -> tuple[np.ndarray, np.ndarray]:
    """One factor for both surface Gram matrices: F (mode, rank) and weights D (rank, 2) with
    F diag(D[:, c]) Fᵀ = Γ_c (c = radial, axial).

    Simultaneous diagonalisation: Γ_s = Γ_r + Γ_a = L Lᵀ (eigen-decomposition, eigenvalues
    below rtol·max dropped); M_c = L⁺ Γ_c L⁺ᵀ satisfy M_r + M_a = I on the range of Γ_s, so the
    eigenvectors Z of M_r diagonalise both, and F = L Z. Both quadratic forms q̇ᴴΓ_c q̇ then
    follow from the one projection y = Fᵀ q̇ as Σ_i D_ic |y_i|²: rank(Γ_s) ≤ m columns instead
    of rank Γ_r + rank Γ_a (halves the response kernel's product on the wheelset).
    """
    grams = [0.5 * (np.asarray(g) + np.asarray(g).T).real for g in (gram_radial, gram_axial)]
    values, vectors = np.linalg.eigh(grams[0] + grams[1])
    keep = values > rtol * max(values.max(initial=0.0), 0.0)
    if not keep.any():
        return np.zeros((values.size, 1)), np.zeros((1, 2))
    pinv = vectors[:, keep].T / np.sqrt(values[keep])[:, None]          # L⁺ (rank, mode)
    m_radial = pinv @ grams[0] @ pinv.T
    _, z = np.linalg.eigh(0.5 * (m_radial + m_radial.T))
    factor = (vectors[:, keep] * np.sqrt(values[keep])) @ z
    weights = np.stack([np.einsum("ij,ik,kj->j", z, pinv @ g @ pinv.T, z) for g in grams],
                       axis=1)
    return factor, np.clip(weights, 0.0, None)


@dataclass(frozen=True)
class WheelOutputs:
    """Quadratic forms evaluated on the wheel for each n ≥ 0 (from modes.nc).

    ``surfaces[n]``: (factor (mode, rank), weights (rank, 2)) of :func:`joint_gram_factor`
    for the radial (tread) and axial (web + rim faces) Gram matrices; ``points[n]`` (mode,
    point): the physical shape of each point's component (+n; −n uses its conjugate).
    """

    n: np.ndarray
    surfaces: dict
    points: dict
    areas: dict


def wheel_outputs(modes: xr.Dataset, active: Mapping[int, np.ndarray] | None = None
                  ) -> WheelOutputs:
    """Gram factors and point shapes of modes.nc (docs/architecture.md, modes contract)."""
    missing = [v for v in ("surface_gram_radial", "surface_gram_axial", "point_shape")
               if v not in modes]
    if missing:
        raise ValueError(f"modes: missing {', '.join(missing)}; rebuild modes.nc with "
                         "rollnoise.modes (modes contract in docs/architecture.md)")
    n_values = modes["n"].values.astype(int)
    surfaces = {}
    for n in n_values:
        grams = [rotation.harmonic_values(modes, f"surface_gram_{c}", n, ("mode", "mode2"))
                 for c in COMPONENTS]
        if active is not None:         # modes outside the mobility model: rows of zeros
            keep = np.zeros(len(grams[0]), bool)
            keep[active[int(n)]] = True
            grams = [np.where(keep[:, None] & keep[None, :], g, 0.0) for g in grams]
        surfaces[int(n)] = joint_gram_factor(*grams)
    point_index = [list(modes["point"].values).index(p) for p in POINTS]
    component_index = [list(modes["component"].values).index(POINT_COMPONENT[p])
                       for p in POINTS]
    points = {}
    for n in n_values:
        shape = rotation.harmonic_values(modes, "point_shape", n, ("mode", "point", "component"))
        points[int(n)] = shape[:, point_index, component_index].astype(complex)
    areas = {c: float(modes.attrs.get(f"S_{c}", np.nan)) for c in COMPONENTS}
    return WheelOutputs(n=n_values, surfaces=surfaces, points=points, areas=areas)


def roughness_density(frequency, speed_kmh: float, rough: xr.Dataset,
                      contact_filter: xr.Dataset) -> np.ndarray:
    """Filtered combined roughness density G_r (m²/Hz) at the train speed, at the nodes of
    ``frequency`` (a :class:`rollnoise.quadrature.Quadrature` or a uniform grid).

    Band mean squares of ``roughness.nc`` times the contact filter |H|² (``filter_db``). On the
    uniform grid each band is spread over the bins its wavelengths map to
    (roughness.frequency_density, the paper's method); on the adaptive rule, whose panels end
    at f = V/λ_edge, the density is the exact band value r_b²/(V/λ_lower − V/λ_upper)
    (roughness.band_density).
    """
    if not np.allclose(rough["wavelength_centre"].values,
                       contact_filter["wavelength_centre"].values, rtol=1e-9):
        raise ValueError("roughness.nc and contact_filter.nc have different wavelength bands "
                         "(config roughness.wavelength_min_m/max_m); rebuild both")
    filtered = rough["mean_square"].values * 10.0 ** (contact_filter["filter_db"].values / 10)
    args = (speed_kmh / 3.6, rough["wavelength_lower"].values, rough["wavelength_upper"].values,
            filtered)
    if isinstance(frequency, quadrature.Quadrature):
        if frequency.kind == "adaptive":
            return roughness.band_density(frequency.frequency, *args)
        frequency = frequency.frequency
    return roughness.frequency_density(frequency, *args)


def mobility_outputs(mob: xr.Dataset, modes: xr.Dataset) -> WheelOutputs:
    """:func:`wheel_outputs` restricted to the modes the mobility dataset models (those below
    fmax when it counts its poles)."""
    active = ({abs(int(n)): rotation.active_modes(modes, int(n)) for n in mob["n"].values}
              if "pole_count" in mob else None)
    return wheel_outputs(modes, active)


def analysis_bands(frequency) -> dict:
    """One-third-octave bands 10 Hz–10 kHz (nominal) that overlap the grid."""
    frequency = np.asarray(frequency, dtype=float)
    b = bands.third_octave_bands(10.0, 10000.0)
    keep = (b["upper"] > frequency[0]) & (b["lower"] < frequency[-1])
    return {k: v[keep] for k, v in b.items()}


# ----------------------------------------------------------------------------- kernel
def _harmonic_terms(mob: xr.Dataset, model: str, n: int):
    sel = mob.sel(model=model, n=n)
    return (sel["poles"].values, sel["modal_residue"].values, sel["force_residue"].values,
            float(sel["velocity_frequency_offset"].values))


def pole_weights(poles, left, offset: float, frequency, force) -> np.ndarray:
    """c_k(ω) = iω_v (l_k · f)/(iω − λ_k) (freq, pole): q̇ = c @ r (module doc).

    ``force`` (freq, 2): the force on the wheel per direction (radial, axial); ``offset``: the
    velocity frequency offset (rad/s), ω_v = ω + offset.
    """
    iw = 2j * np.pi * np.asarray(frequency, dtype=float)
    c = (np.asarray(force) @ np.asarray(left).T) / (iw[:, None] - np.asarray(poles)[None, :])
    c *= (iw + 1j * offset)[:, None]
    return c


def harmonic_velocity(mob: xr.Dataset, model: str, n: int, frequency, force) -> np.ndarray:
    """Modal velocity amplitudes q̇_n (freq, mode) of signed n for the wheel force ``force``."""
    poles, right, left, offset = _harmonic_terms(mob, model, int(n))
    return pole_weights(poles, left, offset, frequency, force) @ right


def _model_groups(mob: xr.Dataset, models: Sequence[str]) -> list[list[str]]:
    """Models with bit-identical poles and residues (moving_load and its rotating-frame twin)
    share one kernel evaluation; they differ only in velocity factor and band assignment."""
    groups: list[list[str]] = []
    if len(models) < 2:
        return [list(models)]
    position = {str(m): i for i, m in enumerate(mob["model"].values)}
    arrays = [mob[v].transpose("model", ...).values
              for v in ("poles", "modal_residue", "force_residue", "contact_residue")]
    for model in models:
        for group in groups:
            i, j = position[model], position[group[0]]
            if all(np.array_equal(a[i], a[j]) for a in arrays):
                group.append(model)
                break
        else:
            groups.append([model])
    return groups


def _projections(out: WheelOutputs, n_abs) -> tuple[dict, dict]:
    """Per |n| the projection (mode, column) onto [joint surface factor | point shapes] and the
    surface weights (column, 2) of :func:`joint_gram_factor`."""
    projection = {n: np.concatenate([out.surfaces[n][0], out.points[n]], axis=1).astype(complex)
                  for n in n_abs}
    return projection, {n: out.surfaces[n][1] for n in n_abs}


@dataclass(frozen=True)
class GroupKernel:
    """One model group's pole–residue terms laid out for evaluation batched over harmonics.

    Poles of every signed n side by side on one axis, each n with its own count (the modes
    below fmax, ``mobility.pole_count``): ``poles`` (pole,) the distinct pole sets (±n of the
    non-rotating wheel share one) and ``contact`` (pole, 4) their summed contact residues.
    With ``partner`` λ' and ``partner_scale`` α (pole,) the kernel is 1/((iω − λ)(α iω − λ')):
    α = 1 for a mode's pole pair of :func:`second_order_pairs`, α = 0, λ' = −1 for a pole of
    an n whose poles do not pair (``partner_scale`` None: every α = 1). The
    *terms* are the distinct modal responses of the signed harmonics, their poles at
    ``term_slices`` of ``left`` (2, term pole) (force residues) and ``term_poles`` (term pole,)
    the index of each into ``poles`` (None: the identity); per term ``proj_res[t]`` (pole,
    column) = r Φ, ``right[t]`` (pole, mode) or None, ``surface_weights[t]`` (column, 2) of
    the joint Gram factor; ``power_layout`` (:class:`PowerLayout`) sums the squared columns
    side by side into the terms' powers. ``term_of``
    (signed n,) maps harmonics to terms; ``incoherent`` / ``coherent`` (|n|, term) sum the
    terms' powers per |n| for eq. (33) / eq. (35) (same-term pairs), ``coherent_pairs``
    [(|n| index, term, term)] the eq. (35) pairs of different terms. ``singular`` (pole, 2):
    the frequencies ω (rad/s, complex) where each pole's kernel is singular, −iλ and −iλ'/α
    (NaN: none).
    """

    poles: np.ndarray
    partner: np.ndarray | None
    partner_scale: np.ndarray | None
    contact: np.ndarray
    left: np.ndarray
    term_slices: list
    term_poles: np.ndarray | None
    proj_res: list
    right: list | None
    surface_weights: list
    term_of: np.ndarray
    incoherent: np.ndarray
    coherent: np.ndarray
    coherent_pairs: list
    singular: np.ndarray
    power_layout: PowerLayout

    @property
    def column_slices(self) -> list[slice]:
        """Each term's columns among all terms' columns side by side."""
        ends = np.cumsum([0] + [r.shape[1] for r in self.proj_res])
        return [slice(a, b) for a, b in zip(ends[:-1], ends[1:], strict=True)]

    @property
    def term_pole_index(self) -> np.ndarray:
        """The index into ``poles`` of every term pole (column of ``left``)."""
        return np.arange(self.poles.size) if self.term_poles is None else self.term_poles


#: relative size of r_a l_aᵀ + r_b l_bᵀ below which a pole pair is one uncoupled mode
PAIR_TOLERANCE = 1e-9


def second_order_pairs(poles, right, left, contact):
    """The pole–residue terms of uncoupled modes in second-order form, or None.

    Where the modal system is diagonal (non-rotating and moving-load models, eqs. 28–29: mass-
    normalised modes, modal damping), each mode j owns two poles λ_a, λ_b whose residue products
    cancel, r_a l_aᵀ + r_b l_bᵀ = 0 (the displacement of an oscillator has no s/D term), so
    r_a l_aᵀ/(s − λ_a) + r_b l_bᵀ/(s − λ_b) = (λ_a − λ_b) r_a l_aᵀ/((s − λ_a)(s − λ_b)):
    one kernel per mode instead of two. Returns (λ_a, λ_b, r_a, (λ_a − λ_b) l_a,
    (λ_a − λ_b) R_a) per mode, or None if the poles do not pair so (coupled modes).
    """
    if len(poles) % 2:
        return None
    owner = np.argmax(np.abs(right), axis=1)                    # the mode each pole belongs to
    order = np.argsort(owner, kind="stable")
    a, b = order[0::2], order[1::2]
    if not np.array_equal(owner[a], owner[b]) or len(np.unique(owner[a])) != len(a):
        return None
    term_a = right[a, :, None] * left[a, None, :]
    term_b = right[b, :, None] * left[b, None, :]
    scale = np.abs(term_a).max(axis=(1, 2))
    if not np.all(np.abs(term_a + term_b).max(axis=(1, 2)) <= PAIR_TOLERANCE * scale):
        return None
    gap = poles[a] - poles[b]
    return poles[a], poles[b], right[a], gap[:, None] * left[a], gap[:, None] * contact[a]


def model_rows(mob: xr.Dataset, name: str, model: str, signed) -> np.ndarray:
    """The values of mobility variable ``name`` (model, n, …) of one model at the signed
    harmonics ``signed``, (n, …): positional indexing (an xarray selection per variable and
    model costs more than the kernel's bookkeeping around it)."""
    var = mob[name]
    if var.dims[:2] != ("model", "n"):
        var = var.transpose("model", "n", ...)
    i = mob.indexes["model"].get_loc(model)
    rows = mob.indexes["n"].get_indexer(list(signed))
    if np.any(rows < 0):
        raise KeyError(f"mobility dataset has no harmonics {np.asarray(signed)[rows < 0]}")
    return var.values[i, rows]


def _active_terms(mob: xr.Dataset, model: str, signed):
    """Per signed n the poles and residues of its modes below fmax, in second-order form
    where the modes are uncoupled: poles as rows (λ, λ', α) then (module doc, GroupKernel)."""
    def picked(name):
        return model_rows(mob, name, model, signed)

    count = (picked("pole_count") if "pole_count" in mob
             else np.full(len(signed), mob.sizes["pole"]))
    values = [picked(v) for v in ("poles", "modal_residue", "force_residue", "contact_residue")]
    terms = [[v[k, :c] for v in values] for k, c in enumerate(count)]
    for t in terms:
        t[3] = t[3].reshape(-1, 4)
    pairs = [second_order_pairs(*t) for t in terms]
    if all(p is None for p in pairs):
        return terms
    for t, p in zip(terms, pairs, strict=True):      # unpaired poles: α = 0, λ' = −1
        ones = np.ones_like(t[0])
        t[:] = ([np.stack([t[0], -ones, 0 * ones])] + t[1:] if p is None
                else [np.stack([p[0], p[1], np.ones_like(p[0])]), p[2], p[3], p[4]])
    return terms


def _distinct(items, same) -> tuple[list, list]:
    """The distinct items (by ``same``) and the index of each item among them."""
    unique, index = [], []
    for item in items:
        i = next((i for i, u in enumerate(unique) if same(u, item)), None)
        if i is None:
            unique.append(item)
            i = len(unique) - 1
        index.append(i)
    return unique, index


def _harmonic_sums(term_of, signed, n_abs) -> tuple[np.ndarray, np.ndarray, list]:
    """(|n|, term) weights summing term powers per |n|: eq. (33) (incoherent ±n) and eq. (35)
    (coherent; same-term pairs: |q + q|²/2 = 2|q|²), and the eq. (35) pairs of two terms."""
    incoherent, coherent = np.zeros((2, len(n_abs), max(term_of) + 1))
    pairs = []
    for j, na in enumerate(n_abs):
        members = [term_of[k] for k, n in enumerate(signed) if abs(n) == na]
        for t in members:
            incoherent[j, t] += 1.0
        if len(members) == 2 and members[0] != members[1]:
            pairs.append((j, members[0], members[1]))
        else:
            coherent[j, members[0]] = float(len(members))
    return incoherent, coherent, pairs


def _group_kernel(mob: xr.Dataset, model: str, signed, n_abs, projection, surface_weights,
                  keep_modal: bool, modal_modes: Mapping[int, np.ndarray] | None = None
                  ) -> GroupKernel:
    """:class:`GroupKernel` of ``model``; with ``keep_modal`` its right residues, of the modes
    ``modal_modes[|n|]`` only (the others' columns are zero; None: every mode)."""
    terms = _active_terms(mob, model, signed)
    blocks, block_of = _distinct([t[0] for t in terms], np.array_equal)   # distinct pole sets
    block_contact = [sum(t[3] for t, b in zip(terms, block_of, strict=True) if b == i)
                     for i in range(len(blocks))]
    responses = []
    for (_, right, left, _), n, b in zip(terms, signed, block_of, strict=True):
        proj = projection[abs(n)]
        if n < 0:                                     # point shapes of −n: conjugate
            proj = np.concatenate([proj[:, :-2], np.conj(proj[:, -2:])], axis=1)
        modal = None
        if keep_modal:
            modal = right if modal_modes is None else right[:, modal_modes[abs(n)]]
        responses.append((b, left.T, right @ proj, modal))
    distinct, term_of = _distinct(responses, lambda u, v: u[0] == v[0] and all(
        np.array_equal(x, y) for x, y in zip(u[1:3], v[1:3], strict=True)))
    starts = np.cumsum([0] + [p.shape[-1] for p in blocks])
    term_poles = np.concatenate([np.arange(starts[t[0]], starts[t[0] + 1]) for t in distinct])
    sizes = np.cumsum([0] + [t[1].shape[1] for t in distinct])
    incoherent, coherent, pairs = _harmonic_sums(term_of, signed, n_abs)
    flat = np.concatenate(blocks, axis=-1)
    paired = flat.ndim == 2
    weights = [surface_weights[abs(signed[term_of.index(t)])] for t in range(len(distinct))]
    poles = flat[0] if paired else flat
    singular = np.full((poles.size, 2), np.nan, complex)
    singular[:, 0] = -1j * poles
    if paired:
        scale = flat[2].real
        with np.errstate(divide="ignore", invalid="ignore"):
            singular[:, 1] = np.where(scale != 0, -1j * flat[1] / scale, np.nan)
    return GroupKernel(
        poles=poles, partner=flat[1] if paired else None,
        partner_scale=flat[2].real if paired and not np.all(flat[2] == 1) else None,
        contact=np.concatenate(block_contact),
        left=np.concatenate([t[1] for t in distinct], axis=1),
        term_slices=[slice(a, b) for a, b in zip(sizes[:-1], sizes[1:], strict=True)],
        term_poles=None if np.array_equal(term_poles, np.arange(starts[-1])) else term_poles,
        proj_res=[t[2] for t in distinct], right=[t[3] for t in distinct] if keep_modal else None,
        surface_weights=weights, power_layout=_power_layout(weights),
        term_of=np.array(term_of), incoherent=incoherent, coherent=coherent,
        coherent_pairs=pairs, singular=singular)


def cauchy_matrix(kern: GroupKernel, frequency, columns=None) -> np.ndarray:
    """P (freq, pole) = 1/(iω − λ) of the kernel's poles ``columns`` (index array, None: all),
    or 1/((iω − λ)(α iω − λ')) of pole pairs (:class:`GroupKernel`)."""
    iw = 2j * np.pi * np.asarray(frequency, dtype=float)
    take = (lambda v: v) if columns is None else (lambda v: v[columns])
    kernel = np.subtract(iw[:, None], take(kern.poles)[None, :])
    if kern.partner is not None and kern.partner_scale is None:
        kernel *= iw[:, None] - take(kern.partner)[None, :]
    elif kern.partner is not None:
        kernel *= np.multiply.outer(iw, take(kern.partner_scale)) - take(kern.partner)[None, :]
    return np.reciprocal(kernel, out=kernel)


#: Chebyshev points of the far-pole interpolant of a window
FAR_ORDER = 12
#: a pole is far from a window [a, b] when its kernel's singularities lie outside the
#: Bernstein ellipse of parameter FAR_RHO about [a, b]: the interpolation error is ~ FAR_RHO^−p
FAR_RHO = 10.0
#: nodes per window (consecutive nodes; the rule's nodes are sorted)
WINDOW_NODES = 384


def chebyshev_matrix(x, order: int) -> np.ndarray:
    """L (x, order): the values at x ∈ [−1, 1] of the polynomial of degree order − 1 through
    the Chebyshev points x_j = cos((2j + 1)π/2p) (barycentric form, weights (−1)^j sin(...)),
    L @ f(x_j) ≈ f(x); a node on a point takes its value."""
    theta = (2 * np.arange(order) + 1) * np.pi / (2 * order)
    points, weights = np.cos(theta), (-1.0) ** np.arange(order) * np.sin(theta)
    diff = np.asarray(x, dtype=float)[:, None] - points[None, :]
    hit = diff == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        out = weights / diff
    on = hit.any(axis=1)
    out[on] = hit[on]
    return out / out.sum(axis=1, keepdims=True)


def ellipse_parameter(z, lower: float, upper: float) -> np.ndarray:
    """ρ of the Bernstein ellipse about [lower, upper] through each point z (complex; NaN: ∞):
    ρ = |x ± √(x² − 1)| (the larger), x = (z − centre)/half-width."""
    z = np.asarray(z, dtype=complex)
    x = (z - 0.5 * (lower + upper)) / (0.5 * (upper - lower))
    root = np.sqrt(x * x - 1.0)
    rho = np.maximum(np.abs(x + root), np.abs(x - root))
    return np.where(np.isnan(z), np.inf, rho)


@dataclass(frozen=True)
class FarPart:
    """The far poles' part of a window, at its Chebyshev points: Σ_far P_k C_k (point, 4) (the
    contact mobility without its factor iω) and, per force direction j, the projected transfer
    H_tj = Σ_far P_k l_kj (r Φ)_k of every term (direction × point, term × column) in the real
    form of :func:`real_product_matrix`; ``lower``/``upper``: the window (Hz)."""

    contact: np.ndarray
    transfer: np.ndarray
    lower: float
    upper: float

    def weights(self, frequency) -> np.ndarray:
        """The interpolation weights (node, point) of the nodes ``frequency`` (Hz)."""
        x = (2 * np.asarray(frequency) - (self.lower + self.upper)) / (self.upper - self.lower)
        return chebyshev_matrix(x, self.contact.shape[0])

    def contact_at(self, weights) -> np.ndarray:
        """Σ_far P_k C_k (node, 4) at the nodes of ``weights``."""
        return (weights @ self.contact.view(float)).view(complex)

    def velocity_at(self, weights, force) -> np.ndarray:
        """q_far = Σ_j f_j (L H_j) (node, term × column) for the forces ``force`` (node, 2)
        (f_c iω): the coefficients f_j L_i times the points' transfers, one real product."""
        coefficients = (force[:, :, None] * weights[:, None, :]).reshape(len(force), -1)
        return (coefficients.view(float) @ self.transfer).view(complex)


def real_product_matrix(a: np.ndarray) -> np.ndarray:
    """B (2k, 2m) real with x.view(float) @ B = (x @ a).view(float) for complex x (…, k) and
    a (k, m): rows (re, im) of each x_k, columns (re, im) of each output."""
    k, m = a.shape
    out = np.empty((k, 2, m, 2))
    out[:, 0, :, 0] = a.real
    out[:, 0, :, 1] = a.imag
    out[:, 1, :, 0] = -a.imag
    out[:, 1, :, 1] = a.real
    return out.reshape(2 * k, 2 * m)


def far_part(kern: GroupKernel, far: np.ndarray, lower: float, upper: float,
             order: int = FAR_ORDER) -> FarPart:
    """:class:`FarPart` of the poles ``far`` (bool, pole) on the window [lower, upper] (Hz)."""
    theta = (2 * np.arange(order) + 1) * np.pi / (2 * order)
    points = 0.5 * (lower + upper) + 0.5 * (upper - lower) * np.cos(theta)
    p = cauchy_matrix(kern, points) * far[None, :]
    weighted = (kern.left[:, None, :] * p[:, kern.term_pole_index][None, :, :]
                ).reshape(2 * order, -1)                         # (direction × point, pole)
    transfer = np.concatenate([weighted[:, part] @ res for part, res in
                               zip(kern.term_slices, kern.proj_res, strict=True)], axis=1)
    return FarPart(p @ kern.contact, real_product_matrix(transfer), lower, upper)


def near_poles(kern: GroupKernel, lower: float, upper: float, rho: float = FAR_RHO
               ) -> np.ndarray:
    """The poles (bool) whose kernel has a singularity inside the Bernstein ellipse of
    parameter ``rho`` about [lower, upper] (Hz): evaluated directly on that window."""
    scale = 2 * np.pi
    return (ellipse_parameter(kern.singular, scale * lower, scale * upper) < rho).any(axis=1)


def _use_far(kern: GroupKernel, near: np.ndarray, nodes: int, order: int = FAR_ORDER) -> bool:
    """Whether interpolating the far poles is cheaper than evaluating them (complex products
    per window: the far part costs its points' products and the interpolation)."""
    index = kern.term_pole_index
    sizes = np.array([r.shape[1] for r in kern.proj_res])             # columns per term
    per_pole = np.repeat(sizes, [part.stop - part.start for part in kern.term_slices]) + 4
    direct = nodes * (per_pole.sum() + 4 * kern.poles.size)
    near_terms = near[index]
    near_cost = nodes * (per_pole[near_terms].sum() + 4 * np.count_nonzero(near))
    far_cost = order * (2 * per_pole.sum() + 4 * kern.poles.size) \
        + nodes * order * 2 * (sizes.sum() + 2)
    return not near_terms.all() and near_cost + far_cost < direct


def _window_poles(kern: GroupKernel, frequency, keep_modal: bool, size: int = WINDOW_NODES
                  ) -> list[tuple[slice, np.ndarray]]:
    """Windows of ``size`` consecutive nodes and the poles evaluated directly on each
    (:func:`near_poles` where :func:`_use_far`, else all); consecutive windows with all poles
    direct merged into one."""
    out = []
    for a in range(0, frequency.size, size):
        window = slice(a, min(a + size, frequency.size))
        f_w = frequency[window]
        near = np.ones(kern.poles.size, bool)
        if not keep_modal and f_w.size > FAR_ORDER and f_w[-1] > f_w[0]:
            trial = near_poles(kern, f_w[0], f_w[-1])
            if _use_far(kern, trial, f_w.size):
                near = trial
        if out and near.all() and out[-1][1].all():
            out[-1] = (slice(out[-1][0].start, window.stop), near)
        else:
            out.append((window, near))
    return out


def chunk_responses(kern: GroupKernel, frequency, y_track, inv_mass, keep_modal: bool = False,
                    chunk: int = 10000, max_elements: int = 131_072):
    """Per chunk of consecutive nodes: (slice, contact forces f_c (node, 2), projected modal
    velocities q (term, node, column), modal velocities h [term](node, mode) or None).

    Windows of ``WINDOW_NODES`` nodes; in each, the poles near the window
    (:func:`near_poles`) are evaluated at every node, the others through their
    :class:`FarPart` (with ``keep_modal`` or where it does not pay, :func:`_use_far`, every pole
    directly). ``y_track`` (node, 2, 2): rail plus contact mobility."""
    frequency = np.asarray(frequency, dtype=float)
    index = kern.term_pole_index
    column_slices = kern.column_slices
    columns = column_slices[-1].stop
    for window, near in _window_poles(kern, frequency, keep_modal):
        f_w = frequency[window]
        far = None if near.all() else far_part(kern, ~near, f_w[0], f_w[-1])
        near_cols = np.flatnonzero(near)
        near_terms = near[index]
        position = np.cumsum(near) - 1
        term_cols = position[index[near_terms]]              # near term poles in near_cols
        counts = [np.count_nonzero(near_terms[part]) for part in kern.term_slices]
        offsets = np.cumsum([0] + counts)
        active = [t for t, k in enumerate(counts) if k]
        if far is None:
            residues, left, contact = kern.proj_res, kern.left, kern.contact
        else:
            residues = [res[near_terms[part]] for part, res in
                        zip(kern.term_slices, kern.proj_res, strict=True)]
            left, contact = kern.left[:, near_terms], kern.contact[near_cols]
        width = max(near_cols.size, columns)
        rows = int(max(64, min(chunk, max_elements // width)))
        for start in range(window.start, window.stop, rows):
            sl = slice(start, min(start + rows, window.stop))
            f = frequency[sl]
            iw = 2j * np.pi * f
            p = cauchy_matrix(kern, f, None if far is None else near_cols)
            y_w = p @ contact
            if far is not None:
                weights = far.weights(f)
                y_w += far.contact_at(weights)
            y_w = y_w * iw[:, None] + inv_mass[None, :] / iw[:, None]
            fc = contact_forces(f, y_w.reshape(-1, 2, 2), y_track[sl], 0.0)
            # modal weights c = P ∘ (l·(−f_c) iω) (sign irrelevant), then q̇ = c @ (r Φ) per term
            g = fc * iw[:, None]
            c = g @ left
            c *= p if (kern.term_poles is None and far is None) else p[:, term_cols]
            # far poles: q_t = Σ_j (f_c iω)_j H_tj; near poles: c @ (r Φ) per term
            q = (np.empty((f.size, columns), complex) if far is None
                 else far.velocity_at(weights, g))
            for t in active:
                near_q = c[:, offsets[t]:offsets[t + 1]] @ residues[t]
                if far is None:
                    q[:, column_slices[t]] = near_q
                else:
                    q[:, column_slices[t]] += near_q
            h = ([c[:, part] @ kern.right[t] for t, part in enumerate(kern.term_slices)]
                 if keep_modal else None)
            yield sl, fc, q, h


@dataclass(frozen=True)
class PowerLayout:
    """Where each term's columns lie among all terms' columns side by side: ``surface``
    (term, 2) the first and end column of its joint-factor surface columns, ``weights`` their
    radial and axial weights D (width, 2) per term, ``points`` (term, 2) its two point
    columns (right after its surface columns)."""

    surface: np.ndarray
    weights: list
    points: np.ndarray

    def powers(self, square: np.ndarray) -> np.ndarray:
        """The terms' mean-square densities (term, node, 4) = (radial, axial, contact,
        web_centre) of the squared columns ``square`` (column, node): :func:`_column_power` of
        every term at once (Dᵀ of each term times its rows of ``square``)."""
        out = np.empty((len(self.weights), 4, square.shape[1]))
        for t, ((a, b), w) in enumerate(zip(self.surface, self.weights, strict=True)):
            np.matmul(w.T, square[a:b], out=out[t, :2])
        out[:, 2:] = square[self.points]
        return out.transpose(0, 2, 1)


def _power_layout(surface_weights) -> PowerLayout:
    """:class:`PowerLayout` of terms with the joint-factor weights ``surface_weights`` (each
    (width, 2))."""
    widths = np.array([w.shape[0] for w in surface_weights])
    starts = np.concatenate([[0], np.cumsum(widths + 2)[:-1]])
    return PowerLayout(np.stack([starts, starts + widths], axis=1), list(surface_weights),
                       (starts + widths)[:, None] + np.arange(2))


def _column_power(q: np.ndarray, surface_weights: np.ndarray) -> np.ndarray:
    """Mean-square densities (…, freq, 4) = (radial, axial, contact, web_centre) of projected
    modal velocities q (…, freq, column): Σ_i D_ic |y_i|² over the surface columns, |.|² of
    the two point columns."""
    square = np.square(q.real)
    square += np.square(q.imag)
    width = surface_weights.shape[-2]
    return np.concatenate([np.matmul(square[..., :width], surface_weights),
                           square[..., width:]], axis=-1)


def _harmonic_power(kern: GroupKernel, q, power, coherent: bool) -> np.ndarray:
    """Mean-square densities per |n| (|n|, freq, 4): eq. (33) sums the ±n powers, eq. (35)
    the power of (q̇₊ₙ + q̇₋ₙ)/√2."""
    per_n = np.tensordot(kern.coherent if coherent else kern.incoherent, power, axes=1)
    if coherent:
        for j, a, b in kern.coherent_pairs:
            per_n[j] += _column_power((q[a] + q[b]) / np.sqrt(2), kern.surface_weights[a])
    return per_n


def _accumulate_modal(target, kern: GroupKernel, h, signed, n_abs, g, f, weights,
                      offsets, coherent: bool):
    """Band cross-spectral matrices of the modal velocities of one model, ``target[j]``
    (band, mode, mode) over the modes of |n| = ``n_abs[j]`` that the model holds (eqs. 33/35
    combinations, frame shift as in the mean squares); ``weights[k]``: the chunk's
    :func:`band_nodes` for signed harmonic k (shifted for the rotating-frame model)."""
    for j, na in enumerate(n_abs):
        pair = [k for k, n in enumerate(signed) if abs(n) == na]
        hs = [h[kern.term_of[k]] for k in pair]
        if coherent and len(pair) == 2:
            hs, pair = [(hs[0] + hs[1]) / np.sqrt(2)], pair[:1]
        for hk, k in zip(hs, pair, strict=True):
            if offsets[k] != 0.0:
                hk = hk * ((2 * np.pi * f + offsets[k]) / (2 * np.pi * f))[:, None]
            _accumulate_cross(target[j], hk, g, weights[k])


def response_bands(mob: xr.Dataset, modes: xr.Dataset, frequency, y_rail, y_contact,
                   density=None, models: Sequence[str] | None = None, chunk: int = 10000,
                   keep_modal: bool = False, band_set: Mapping | None = None,
                   rail_cross_sign: float = 1.0, max_elements: int = 131_072,
                   rail_integral=None, outputs: WheelOutputs | None = None) -> xr.Dataset:
    """Band-integrated contact forces and wheel mean-square velocities of every model: the
    dataset of :func:`band_results` (same arguments)."""
    out = mobility_outputs(mob, modes) if outputs is None else outputs
    res = band_results(mob, modes, frequency, y_rail, y_contact, density, models, chunk,
                       keep_modal, band_set, rail_cross_sign, max_elements, rail_integral, out)
    ds = results_dataset(res, out, mob)
    ds.attrs.update(frequency_rule=res.kind, frequency_nodes=int(res.nodes[0]))
    return ds


@dataclass(frozen=True)
class BandResults:
    """The band integrals of :func:`band_results` as arrays, model axis first after the
    [with roughness, per unit roughness] axis of ``ms`` and ``point``: ``ms`` (2, model, |n|,
    band, component), ``point`` (2, model, |n|, band, point), ``force`` and
    ``force_transfer`` (model, band, direction), ``rail`` (model, band, 2 or 3) or None,
    ``modal`` per |n| the band cross-spectral matrices (model, band, mode, mode) of the modes
    ``modal_modes[j]`` (indices into the mode axis; those the models hold), or None;
    ``band_in_grid`` (band,), ``nodes`` (model,) the size of the rule each model was
    integrated on, ``kind`` the rule's kind."""

    models: list
    n_abs: list
    band_set: dict
    ms: np.ndarray
    point: np.ndarray
    force: np.ndarray
    force_transfer: np.ndarray
    rail: np.ndarray | None
    modal: np.ndarray | None
    band_in_grid: np.ndarray
    nodes: np.ndarray
    kind: str
    modal_modes: list | None = None


def merged_results(parts: Sequence[BandResults], models: Sequence[str]) -> BandResults:
    """The results of several model groups (each on its own frequency rule, the same bands)
    as one, models in the order ``models``."""
    first = parts[0]
    for p in parts[1:]:
        if not (p.n_abs == first.n_abs and p.kind == first.kind
                and np.array_equal(p.band_set["nominal"], first.band_set["nominal"])
                and np.array_equal(p.band_in_grid, first.band_in_grid)
                and (p.rail is None) == (first.rail is None)
                and (p.modal is None) == (first.modal is None)
                and (p.modal is None or all(np.array_equal(a, b) for a, b in
                                            zip(p.modal_modes, first.modal_modes,
                                                strict=True)))):
            raise ValueError("response: model groups integrated on different bands or "
                             "harmonics cannot be merged")
    where = {m: (k, i) for k, p in enumerate(parts) for i, m in enumerate(p.models)}
    take = [where[m] for m in models]

    def stacked(name, axis=0):
        arrays = [getattr(parts[k], name) for k, _ in take]
        if arrays[0] is None:
            return None
        return np.stack([np.take(a, i, axis=axis) for a, (_, i) in
                         zip(arrays, take, strict=True)], axis=axis)

    modal = None if first.modal is None else [
        np.stack([parts[k].modal[j][i] for k, i in take]) for j in range(len(first.n_abs))]
    return BandResults(list(models), first.n_abs, first.band_set, stacked("ms", 1),
                       stacked("point", 1), stacked("force"), stacked("force_transfer"),
                       stacked("rail"), modal, first.band_in_grid,
                       stacked("nodes"), first.kind, first.modal_modes)


def band_results(mob: xr.Dataset, modes: xr.Dataset, frequency, y_rail, y_contact,
                 density=None, models: Sequence[str] | None = None, chunk: int = 10000,
                 keep_modal: bool = False, band_set: Mapping | None = None,
                 rail_cross_sign: float = 1.0, max_elements: int = 131_072,
                 rail_integral=None, outputs: WheelOutputs | None = None) -> BandResults:
    """Band-integrated contact forces and wheel mean-square velocities of every model.

    ``frequency``: the frequency rule, a :class:`rollnoise.quadrature.Quadrature` (nodes and
    weights; adaptive or uniform) or a uniform grid (Hz, the paper's bins); ``y_rail``,
    ``y_contact``: (node, 2, 2) at its nodes (track.rail_mobility_matrix,
    contact.contact_mobility_from_dataset); ``density``: the roughness density G_r (m²/Hz) at
    the nodes (None: 1 m²/Hz, the per-unit-roughness transfer). Memory is bounded: chunks of
    at most ``chunk`` nodes and ``max_elements`` complex numbers in the (node × pole) matrix P
    of the poles evaluated directly and in the (node × column) velocities of all terms
    (:func:`chunk_responses`); nothing of size (model, n, mode, node) is formed.
    ``rail_integral`` (node, 2): the rail's ∫|α(x)|²dx per direction (vertical, lateral) at
    the nodes (:func:`rollnoise.rail.integrated_squared_receptance`) adds the rail's band
    ∫⟨v²⟩dx driven by the contact forces; a third column (|T|²/d times the vertical one,
    :func:`rollnoise.rail.sleeper_transmissibility`) adds the sleepers' summed ⟨v²⟩;
    ``outputs``: :func:`mobility_outputs` of ``mob`` and ``modes`` if already formed. Returns
    the :class:`BandResults` (model, band[, n, component | point | direction]) of the module
    doc; :func:`results_dataset` makes them the response dataset.
    """
    quad = (frequency if isinstance(frequency, quadrature.Quadrature)
            else quadrature.uniform_grid_quadrature(frequency))
    frequency = quad.frequency
    nf = frequency.size
    if np.shape(y_rail) != (nf, 2, 2) or np.shape(y_contact) != (nf, 2, 2):
        raise ValueError("rail/contact mobilities are not on the response frequency nodes "
                         f"({nf}); evaluate them at the quadrature's nodes")
    if list(mob["direction"].values) != list(COMPONENTS):
        raise ValueError(f"mobility: directions must be {COMPONENTS}, got "
                         f"{list(mob['direction'].values)}")
    models = mobility.check_models(list(models) if models is not None
                                   else [str(m) for m in mob["model"].values])
    density = np.ones(nf) if density is None else np.asarray(density, dtype=float)
    if density.shape != (nf,) or np.any(density < 0) or not np.all(np.isfinite(density)):
        raise ValueError("roughness density must be finite, >= 0 and on the frequency nodes")
    band_set = dict(band_set) if band_set is not None else analysis_bands(frequency)
    lower, upper = band_set["lower"], band_set["upper"]
    nb = lower.size
    signed = [int(v) for v in mob["n"].values]
    out = mobility_outputs(mob, modes) if outputs is None else outputs
    n_abs = sorted({abs(n) for n in signed})
    missing = [n for n in n_abs if n not in out.surfaces]
    if missing:
        raise ValueError(f"modes.nc lacks harmonics {missing} of the mobility dataset")
    y_rail = rail_in_wheel_axes(y_rail, rail_cross_sign)
    nm, nn = len(models), len(n_abs)
    nmode = mob.sizes["mode"]
    ms = np.zeros((2, nm, nn, nb, len(COMPONENTS)))      # [with roughness, per unit]
    point = np.zeros((2, nm, nn, nb, len(POINTS)))
    force = np.zeros((nm, nb, 2))
    force_transfer = np.zeros((nm, nb, 2))
    rail = None if rail_integral is None else np.zeros((nm, nb, np.shape(rail_integral)[-1]))
    if rail is not None and np.shape(rail_integral) not in ((nf, 2), (nf, 3)):
        raise ValueError(f"rail_integral must be (node, 2 or 3) on the {nf} response nodes")
    modal_modes = modal = None
    if keep_modal:                   # per |n| the modes the models hold, (model, band, a, a)
        modal_modes = {n: (rotation.active_modes(modes, n) if "pole_count" in mob
                           else np.arange(nmode)) for n in n_abs}
        modal = [np.zeros((nm, nb, modal_modes[n].size, modal_modes[n].size), complex)
                 for n in n_abs]
    projection, surface_weights = _projections(out, n_abs)
    inv_mass = mob["rigid_body_inverse_mass"].values.reshape(4)
    index = {m: i for i, m in enumerate(models)}
    if quad.kind == "uniform":       # sparse over the whole grid once, sliced per chunk
        whole = {0.0: quad.band_weights(lower, upper).tocsc()}

        def band_matrix(shift, sl):
            if shift not in whole:
                whole[shift] = quad.band_weights(lower, upper, shift).tocsc()
            return whole[shift][:, sl].tocsr()
    else:                            # dense per chunk (one band per node)
        def band_matrix(shift, sl):
            return quad.band_weights(lower, upper, shift, sl)
    y_track = y_rail + y_contact
    harmonic_index = [n_abs.index(abs(n)) for n in signed]
    for group in _model_groups(mob, models):
        kern = _group_kernel(mob, group[0], signed, n_abs, projection, surface_weights,
                             keep_modal, modal_modes)
        offsets = {m: model_rows(mob, "velocity_frequency_offset", m, signed) for m in group}
        # shifted band assignment (rotating-frame models): the shift of each signed n (Hz)
        shifted = {m: [o / (2 * np.pi) for o in offsets[m]] for m in group
                   if np.any(offsets[m] != 0)}
        chunks = chunk_responses(kern, frequency, y_track, inv_mass, keep_modal, chunk,
                                 max_elements)
        for sl, fc, q, h in chunks:
            f = frequency[sl]
            g = density[sl]
            w0 = band_matrix(0.0, sl)
            nodes0 = None                      # band_nodes(w0), once per chunk
            f2 = np.abs(fc) ** 2
            if rail is not None:     # ∫⟨v²⟩dx = ω²|F|²∫|α|²dx per direction (rollnoise.rail)
                drive = f2 if rail.shape[-1] == 2 else f2[:, [0, 1, 0]]   # sleepers: vertical
                rail_band = w0 @ (drive * (g * np.square(2 * np.pi * f))[:, None]
                                  * rail_integral[sl])
            f2 = w0 @ np.concatenate([f2 * g[:, None], f2], axis=1)        # (band, 4)
            square = np.square(q.real.T)
            square += np.square(q.imag.T)
            power = kern.power_layout.powers(square)                        # (term, F, 4)
            q = [q[:, part] for part in kern.column_slices]
            for m in group:
                i = index[m]
                force[i] += f2[:, :2]
                force_transfer[i] += f2[:, 2:]
                if rail is not None:
                    rail[i] += rail_band
                coherent = m in COHERENT_MODELS
                if m not in shifted:
                    per_n = _harmonic_power(kern, q, power, coherent)          # (|n|, F, 4)
                    both = np.stack([per_n * g[None, :, None], per_n])          # (2, |n|, F, 4)
                    per = w0 @ both.transpose(2, 0, 1, 3).reshape(f.size, -1)
                    per = per.reshape(nb, 2, nn, 4).transpose(1, 2, 0, 3)      # (2, |n|, band, 4)
                    ms[:, i] += per[..., :2]
                    point[:, i] += per[..., 2:]
                else:                          # velocity i(ω + offset) q̇, assigned to ω + offset
                    omega = 2 * np.pi * f
                    scale = np.square((omega[None, :] + offsets[m][:, None]) / omega[None, :])
                    pw = power[kern.term_of] * scale[:, :, None]            # (signed n, F, 4)
                    per = _shifted_band_sums(quad, lower, upper, shifted[m], sl, np.concatenate(
                        [pw * g[None, :, None], pw], axis=2), band_matrix)  # (signed n, band, 8)
                    per = per.reshape(len(signed), nb, 2, 4).transpose(2, 0, 1, 3)
                    for k, j in enumerate(harmonic_index):
                        ms[:, i, j] += per[:, k, :, :2]
                        point[:, i, j] += per[:, k, :, 2:]
                if keep_modal:
                    if m in shifted:
                        weights = [band_nodes(band_matrix(w, sl)) for w in shifted[m]]
                    else:
                        nodes0 = band_nodes(w0) if nodes0 is None else nodes0
                        weights = [nodes0] * len(signed)
                    _accumulate_modal([block[i] for block in modal], kern, h, signed, n_abs,
                                      g, f, weights, offsets[m], coherent)
    return BandResults(list(models), n_abs, band_set, ms, point, force, force_transfer, rail,
                       modal, quad.bands_covered(lower, upper).astype(np.int8),
                       np.full(nm, quad.size), quad.kind,
                       None if modal_modes is None else [modal_modes[n] for n in n_abs])


def _shifted_band_sums(quad: quadrature.Quadrature, lower, upper, shifts, sl, values,
                       band_matrix) -> np.ndarray:
    """Σ_f W_k[b, f] values[k, f] (shift, band, column): the band integrals of ``values``
    (shift, node, column) at the nodes ``sl``, node f of the k-th set moved to |f + shifts[k]|
    (:meth:`rollnoise.quadrature.Quadrature.band_weights`; ``band_matrix(shift, sl)`` gives
    them on the uniform grid); on the adaptive rule every shift's band of every node at once."""
    if quad.kind == "uniform":
        return np.stack([band_matrix(s, sl) @ v for s, v in zip(shifts, values, strict=True)])
    band = quad.node_bands(lower, upper, np.asarray(shifts)[:, None], sl)
    k, node = np.nonzero(band >= 0)
    flat = (k * lower.size + band[k, node]).astype(np.intp)
    weighted = values[k, node] * quad.weight[sl][node, None]
    out = np.zeros((len(shifts) * lower.size, values.shape[-1]))
    for col in range(values.shape[-1]):
        out[:, col] = np.bincount(flat, weights=weighted[:, col], minlength=out.shape[0])
    return out.reshape(len(shifts), lower.size, -1)


def band_nodes(w) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """(band, nodes, weights) of every band with nodes in the weights ``w`` (band, node): a
    dense array or a scipy.sparse CSR matrix. A chunk of consecutive nodes of the adaptive
    rule touches one or two bands."""
    out = []
    if isinstance(w, np.ndarray):
        for b in np.flatnonzero(w.any(axis=1)):
            cols = np.flatnonzero(w[b])
            out.append((b, cols, w[b, cols]))
        return out
    for b in np.flatnonzero(np.diff(w.indptr)):
        lo, hi = w.indptr[b], w.indptr[b + 1]
        out.append((b, w.indices[lo:hi], w.data[lo:hi]))
    return out


def _accumulate_cross(target: np.ndarray, h: np.ndarray, g: np.ndarray, nodes):
    """target[b] += Σ_f w[b, f] g_f h_f h_fᴴ (band cross-spectral matrices, mode × mode) over
    the chunk's :func:`band_nodes` ``nodes``."""
    for b, cols, data in nodes:
        a = h[cols] * np.sqrt(data * g[cols])[:, None]
        target[b] += a.T @ a.conj()


def results_dataset(res: BandResults, out: WheelOutputs, mob: xr.Dataset) -> xr.Dataset:
    """The response dataset of :class:`BandResults` (variables, coordinates and attributes:
    docs/architecture.md, response stage)."""
    models, n_abs, band_set = res.models, res.n_abs, res.band_set
    ms, point, force, force_transfer, modal = (res.ms, res.point, res.force,
                                               res.force_transfer, res.modal)
    rail = res.rail
    extra = {}
    if rail is not None:
        extra["rail_integrated_mean_square_velocity"] = (
            ("model", "band", "direction"), rail[..., :2], {
            "units": "m3 s-2", "long_name": "band rail mean-square velocity integrated along "
            "the rail, both sides of the contact, per direction (each driven by its own contact "
            "force component)"})
        if rail.shape[-1] == 3:
            extra["sleeper_summed_mean_square_velocity"] = (("model", "band"), rail[..., 2], {
                "units": "m2 s-2", "long_name": "band vertical mean-square velocity of the "
                "sleepers summed over all sleepers (continuous-support equivalent: "
                "|T|^2/d times the rail's integral, rollnoise.rail)"})
    extra["band_in_grid"] = ("band", res.band_in_grid, {
        "units": "1", "long_name": "band wholly inside the integration range"})
    coords = {
        "model": list(models), "n": ("n", np.asarray(n_abs), {
            "long_name": "nodal diameters |n| (+n and -n combined, eqs. 32-35)", "units": "1"}),
        "band": ("band", band_set["nominal"], {"units": "Hz",
                                               "long_name": "one-third-octave band (nominal)"}),
        "band_centre": ("band", band_set["centre"], {"units": "Hz", "long_name": "exact centre"}),
        "band_lower": ("band", band_set["lower"], {"units": "Hz", "long_name": "lower edge"}),
        "band_upper": ("band", band_set["upper"], {"units": "Hz", "long_name": "upper edge"}),
        "component": list(COMPONENTS), "point": list(POINTS),
        "direction": ["vertical", "lateral"],
    }
    data = {}
    data["mean_square_velocity"] = (("model", "n", "band", "component"), ms[0], {
        "units": "m2 s-2", "long_name": "band mean-square normal velocity, averaged over time, "
        "circumference and the radiating surface (radial: tread; axial: web and rim faces)"})
    data["point_mean_square_velocity"] = (("model", "n", "band", "point"), point[0], {
        "units": "m2 s-2", "long_name": "band mean-square velocity averaged over time and "
        "circumference at the point's radius: radial at the contact, axial at the web centre"})
    data["mean_square_velocity_transfer"] = (("model", "n", "band", "component"), ms[1], {
        "units": "m2 s-2 m-2 Hz", "long_name": "mean_square_velocity per unit roughness "
        "density (G_r = 1 m2/Hz over the band)"})
    data["point_mean_square_velocity_transfer"] = (("model", "n", "band", "point"), point[1], {
        "units": "m2 s-2 m-2 Hz", "long_name": "point_mean_square_velocity per unit roughness "
        "density (G_r = 1 m2/Hz over the band)"})
    data["contact_force"] = (("model", "band", "direction"), force, {
        "units": "N2", "long_name": "band mean-square contact force (eq. 30)"})
    data["contact_force_transfer"] = (("model", "band", "direction"), force_transfer, {
        "units": "N2 m-2 Hz", "long_name": "contact_force per unit roughness density "
        "(G_r = 1 m2/Hz over the band; eq. 30)"})
    if modal is not None:
        packed, pair_coords = packed_cross_spectra(modal, res.modal_modes, n_abs,
                                                   mob["mode"].values)
        data["modal_velocity_cross_spectrum"] = (("model", "band", "pair"), packed, {
            "units": "kg-1 m2 s-2", "long_name": "band cross-spectral matrix M of modal "
            "velocities, ±n combined (<v2> = tr(Gram M), W = 2 Re tr(R_n M)): the element "
            "(pair_mode, pair_mode2) of M for |n| = pair_n, upper triangle (pair_mode <= "
            "pair_mode2) of the modes the model holds; M is Hermitian and zero elsewhere "
            "(rollnoise.interaction.cross_spectrum_matrices)"})
        coords.update(pair_coords)
    ds = xr.Dataset({**data, **extra}, coords=coords)      # one merge, not one per variable
    if modal is not None:            # the stored values do not compress (zeros are not stored)
        ds["modal_velocity_cross_spectrum"].encoding["zlib"] = False
    ds.attrs.update(
        speed_kmh=float(mob.attrs.get("speed_kmh", np.nan)),
        omega=float(mob.attrs.get("omega", np.nan)),
        S_radial=out.areas["radial"], S_axial=out.areas["axial"],
        combination="nonrotating: coherent (eq. 35); other models: incoherent (eq. 33)",
        frame_assignment="moving_load_rotating_frame: harmonic n assigned to f + n Omega/2pi "
                         "(negative frequencies folded onto |f|)",
        axes="vertical downward (= wheel radial outward), lateral = wheel +z")
    return ds


def packed_cross_spectra(modal: Sequence[np.ndarray], modal_modes: Sequence[np.ndarray],
                         n_abs, mode_values) -> tuple[np.ndarray, dict]:
    """The upper triangles of the band cross-spectral matrices ``modal[j]`` (model, band, a, a)
    of the modes ``modal_modes[j]`` of |n| = ``n_abs[j]``, side by side on one axis ``pair``
    (model, band, pair), and its coordinates ``pair_n``, ``pair_mode``, ``pair_mode2``."""
    values, n_of, first, second = [], [], [], []
    for block, keep, n in zip(modal, modal_modes, n_abs, strict=True):
        i, j = np.triu_indices(keep.size)
        values.append(block[:, :, i, j])
        n_of.append(np.full(i.size, n))
        first.append(np.asarray(mode_values)[keep[i]])
        second.append(np.asarray(mode_values)[keep[j]])
    coords = {
        "pair_n": ("pair", np.concatenate(n_of), {
            "units": "1", "long_name": "nodal diameters |n| of the cross-spectrum element"}),
        "pair_mode": ("pair", np.concatenate(first), {
            "units": "1", "long_name": "row mode of the cross-spectrum element"}),
        "pair_mode2": ("pair", np.concatenate(second), {
            "units": "1", "long_name": "column mode of the cross-spectrum element"})}
    return np.concatenate(values, axis=-1), coords


def cross_spectrum_matrices(response: xr.Dataset) -> xr.DataArray:
    """The band cross-spectral matrices M (model, n, band, mode, mode2) of a response dataset
    written with ``radiation.model: modal``: its packed upper triangles
    (``modal_velocity_cross_spectrum``) completed by M_ji = conj(M_ij), zero for the modes a
    harmonic does not hold."""
    packed = response["modal_velocity_cross_spectrum"]
    n_values = np.unique(packed["pair_n"].values)
    modes = np.union1d(packed["pair_mode"].values, packed["pair_mode2"].values)
    n_index = np.searchsorted(n_values, packed["pair_n"].values)
    i = np.searchsorted(modes, packed["pair_mode"].values)
    j = np.searchsorted(modes, packed["pair_mode2"].values)
    values = packed.transpose("model", "band", "pair").values
    out = np.zeros((values.shape[0], n_values.size, values.shape[1], modes.size, modes.size),
                   complex)
    out[:, n_index, :, j, i] = np.conj(values).transpose(2, 0, 1)
    out[:, n_index, :, i, j] = values.transpose(2, 0, 1)
    return xr.DataArray(out, dims=("model", "n", "band", "mode", "mode2"), coords={
        "model": packed["model"].values, "n": n_values, "band": packed["band"].values,
        "mode": modes, "mode2": modes}, attrs={"units": packed.attrs.get("units", ""),
                                               "long_name": "band cross-spectral matrix M"})


def track_mobility_function(params: Mapping, speed_kmh: float):
    """Y_t(f) = rail (in the wheel's axes) + contact mobility (freq, 2, 2) at frequencies f (Hz)
    at train speed ``speed_kmh``, from the config slices ``track``, ``contact``, ``material``:
    the Timoshenko track (rollnoise.track) and the Hertz contact spring with the lateral creep
    damper (rollnoise.contact), cheap at any frequencies, so every response job evaluates them
    at its own nodes. The Hertz contact is solved once."""
    track.check_track(params["track"])
    hertz = contact.wheel_rail_hertz(params["contact"], params["material"])
    k_v = hertz.stiffness
    k_t = contact.lateral_contact_stiffness(hertz, params["material"])
    creep = speed_kmh / 3.6 / contact.creep_damping_times_speed(
        hertz, params["material"], params["contact"]["creep_coefficient_c22"])

    def mobility(frequency, rail_cross_sign: float = 1.0):
        f = np.atleast_1d(np.asarray(frequency, dtype=float))
        iw = 2j * np.pi * f
        out = np.empty((f.size, 2, 2), dtype=complex)
        out[:, 0, 0] = track.rail_point_mobility(f, params["track"], "vertical")
        out[:, 1, 1] = track.rail_point_mobility(f, params["track"], "lateral")
        out[:, 0, 1] = out[:, 1, 0] = rail_cross_sign * track.cross_mobility(
            out[:, 0, 0], out[:, 1, 1], params["track"]["cross_factor"])
        out[:, 0, 0] += iw / k_v
        out[:, 1, 1] += iw / k_t + creep
        return out

    return mobility


def wheel_response(mob: xr.Dataset, modes: xr.Dataset, rough: xr.Dataset,
                   contact_filter: xr.Dataset, params: Mapping, speed_kmh: float,
                   rule: quadrature.Quadrature | None = None, band_set: Mapping | None = None
                   ) -> xr.Dataset:
    """The response stage of one (wheel, speed): the frequency rules of config ``frequency``
    (:func:`group_rules`, or ``rule`` with its ``band_set`` for every model), rail and contact
    mobilities and the filtered roughness at their nodes, then :func:`response_bands`.
    ``params``: config slices frequency, track, contact, material, radiation."""
    track_mobility = track_mobility_function(params, speed_kmh)
    models = [str(m) for m in mob["model"].values]
    if rule is not None:
        rules = [(models, rule, band_set)]
    else:
        edges = np.append(rough["wavelength_lower"].values, rough["wavelength_upper"].values[-1])
        rules = group_rules(params["frequency"], mob, speed_kmh, edges, track_mobility)
    outputs = mobility_outputs(mob, modes)
    res = merged_results([_response_on_rule(mob, modes, rough, contact_filter, params,
                                            speed_kmh, group, group_rule, group_bands,
                                            track_mobility, outputs)
                          for group, group_rule, group_bands in rules], models)
    ds = results_dataset(res, outputs, mob)
    ds["frequency_nodes"] = ("model", res.nodes, {
        "units": "1", "long_name": "nodes of the frequency rule the model was integrated on "
        "(adaptive: one rule per group of models with the same poles)"})
    ds.attrs.update(frequency_rule=res.kind,
                    frequency_nodes=int(sum(r.size for _, r, _ in rules)))
    return ds


def group_rules(frequency: Mapping, mob: xr.Dataset, speed_kmh: float, wavelength_edges,
                track_mobility) -> list[tuple[list[str], quadrature.Quadrature, dict]]:
    """(models, rule, band set) per group of models with the same poles
    (:func:`_model_groups`): config ``frequency.grid: adaptive`` builds each group's rule from
    its own poles and coupled poles (:func:`coupled_poles`) and the break points — a group's
    integrand has no other poles, so nodes at the other groups' poles would buy nothing (the
    groups' rules together hold about half the nodes of one rule for all groups on each);
    ``uniform`` gives one grid for every model."""
    models = [str(m) for m in mob["model"].values]
    if frequency.get("grid", "adaptive") == "uniform":
        rule, band_set = quadrature.response_quadrature(frequency, mob, speed_kmh,
                                                        wavelength_edges)
        return [(models, rule, band_set)]
    span, _ = quadrature.analysis_range(frequency)
    out = []
    for group in _model_groups(mob, models):
        extra = coupled_poles(mob, group[0], track_mobility, *span)
        rule, band_set = quadrature.response_quadrature(frequency, mob, speed_kmh,
                                                        wavelength_edges, models=group,
                                                        extra_poles=[extra])
        out.append((group, rule, band_set))
    return out


def _response_on_rule(mob, modes, rough, contact_filter, params, speed_kmh, models, rule,
                      band_set, track_mobility, outputs) -> BandResults:
    """:func:`band_results` of ``models`` on one frequency rule, with the rail and contact
    mobilities, the filtered roughness and the rail's and sleepers' integrals at its nodes."""
    y_track = track_mobility(rule.frequency)
    density = roughness_density(rule, speed_kmh, rough, contact_filter)
    rail_integral = np.stack([rail.integrated_squared_receptance(rule.frequency,
                                                                 params["track"], d)
                              for d in ("vertical", "lateral")], axis=1)
    sleepers = (np.abs(rail.sleeper_transmissibility(rule.frequency, params["track"])) ** 2
                / params["track"]["support_spacing"] * rail_integral[:, 0])
    rail_integral = np.column_stack([rail_integral, sleepers])
    # Y_t holds rail + contact; band_results adds them, so pass the sum once
    modal = params.get("radiation", {}).get("model") == "modal"
    return band_results(mob, modes, rule, y_track, np.zeros_like(y_track), density,
                        models=models, band_set=band_set, rail_integral=rail_integral,
                        outputs=outputs, keep_modal=modal)


# ----------------------------------------------------------------------------- coupled poles
def _contact_terms(mob: xr.Dataset, model: str):
    """Poles λ_k (pole,) and contact residues C_k (pole, 2, 2) of every signed n below fmax,
    with the wheel's contact mobility Y_w(s) = s Σ_k C_k/(s − λ_k) + M/s (M the rigid-body
    inverse mass)."""
    signed = mob["n"].values
    poles = model_rows(mob, "poles", model, signed)
    residues = model_rows(mob, "contact_residue", model, signed)
    if "pole_count" in mob:
        count = model_rows(mob, "pole_count", model, signed)
        keep = np.arange(poles.shape[-1]) < count[:, None]
    else:
        keep = np.ones(poles.shape, bool)
    return poles[keep], residues[keep].reshape(-1, 2, 2)


#: realisations of at most this many explicit poles are solved whole (eigvals costs ∝ size³);
#: larger ones are split into pieces of about ``_PIECE_POLES`` explicit poles in the window
_DIRECT_POLES = 40
_PIECE_POLES = 16
#: a piece's realisation holds the poles within this ratio of its frequency span; the others
#: are lumped (:func:`_lumped_below`, and a constant above)
_PIECE_REACH = 1.2
_PIECE_REACH_ABOVE = 1.12
#: a coupled root is converged when its Newton step is below this fraction of its half-width
#: |Re s|; two roots closer than ``_ROOT_MERGE`` half-widths are one root found twice
_ROOT_STEP = 1e-6
_ROOT_MERGE = 1e-4


def _det2(y: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """det Y and its derivative d det Y = tr(adj Y dY) of a stack of 2×2 matrices (…, 2, 2)."""
    value = y[..., 0, 0] * y[..., 1, 1] - y[..., 0, 1] * y[..., 1, 0]
    return value, (dy[..., 0, 0] * y[..., 1, 1] + y[..., 0, 0] * dy[..., 1, 1]
                   - dy[..., 0, 1] * y[..., 1, 0] - y[..., 0, 1] * dy[..., 1, 0])


def _inv2(y: np.ndarray) -> np.ndarray:
    """Y⁻¹ = adj Y/det Y of a 2×2 matrix (inf/NaN where det Y = 0)."""
    return np.array([[y[1, 1], -y[0, 1]], [-y[1, 0], y[0, 0]]]) / (y[0, 0] * y[1, 1]
                                                                   - y[0, 1] * y[1, 0])


def _characteristic_log_slope(s: np.ndarray, lam: np.ndarray, outer: np.ndarray,
                              d: np.ndarray) -> np.ndarray:
    """d/ds log det(sI − Λ + C D⁻¹ Aᵀ) = (det Y)'/det Y + Σ_k 1/(s − λ_k), with
    Y(s) = D + Σ_k a_k c_kᵀ/(s − λ_k) (``outer`` = a_k c_kᵀ flattened (pole, 4)): by
    Sylvester's determinant identity det(sI − Λ + C D⁻¹ Aᵀ) = det(sI − Λ) det Y(s)/det D, whose
    zeros are all eigenvalues of the realisation and which, unlike det Y, has no poles (a
    Newton step from near a free pole is not thrown off by it)."""
    p = 1.0 / (s[:, None] - lam[None, :])
    y = (p @ outer).reshape(-1, 2, 2) + d
    dy = -((p * p) @ outer).reshape(-1, 2, 2)
    value, slope = _det2(y, dy)
    return slope / value + p.sum(axis=1)


def _lumped_below(lam: np.ndarray, outer: np.ndarray, centre: complex):
    """(Q, P) with Σ_k a_k c_kᵀ/(s − λ_k) ≈ Q + P/s near s = ``centre`` (value and slope
    matched): poles far below a frequency act there as a mass (first order in 1/s)."""
    p = 1.0 / (centre - lam)
    value = (p @ outer).reshape(2, 2)
    slope = -((p * p) @ outer).reshape(2, 2)
    mass = -centre * centre * slope
    return value - mass / centre, mass


def _piece_seeds(lam, a, c, outer, d, low: float, high: float) -> np.ndarray:
    """Eigenvalues with imaginary part in [low, high]/1.05…1.05 (rad/s) of a reduced
    realisation: the poles within ``_PIECE_REACH`` of [low, high] explicit, those below lumped
    into Q + P/s (two states at s = 0), those above into a constant, at the piece centre."""
    centre = 1j * np.sqrt(low * high)
    below = lam.imag < low / _PIECE_REACH
    above = lam.imag > high * _PIECE_REACH_ABOVE
    mid = ~below & ~above
    d = d + (outer[above] / (centre - lam[above])[:, None]).sum(axis=0).reshape(2, 2)
    lam_r, a_r, c_r = lam[mid], a[mid], c[mid]
    if below.any():
        value, mass = _lumped_below(lam[below], outer[below], centre)
        d = d + value
        lam_r = np.concatenate([lam_r, np.zeros(2)])
        a_r = np.concatenate([a_r, mass.T])
        c_r = np.concatenate([c_r, np.eye(2)])
    values = np.linalg.eigvals(np.diag(lam_r) - c_r @ _inv2(d) @ a_r.T)
    return values[(values.imag >= low / 1.05) & (values.imag < high * 1.05)]


def _window_zeros(lam, a, b, d, low: float, high: float, iterations: int = 50) -> np.ndarray:
    """The eigenvalues of the realisation Λ − B D⁻¹ (A Λ)ᵀ with imaginary part in [low, high)
    (rad/s), without forming it whole. The span is cut into pieces of about ``_PIECE_POLES``
    poles; each piece's reduced realisation (:func:`_piece_seeds`) gives estimates, which
    Newton's method on the characteristic polynomial of the whole realisation
    (:func:`_characteristic_log_slope`, O(poles) per estimate) refines to convergence (each
    estimate until its step is at rounding): the same eigenvalues to rounding. Eigenvalues on
    a free pole (the uncoupled combination of a degenerate pair: a pole of det Y, not a root,
    which coupled_poles drops anyway), estimates that do not converge and eigenvalues found
    twice are dropped."""
    c = b * lam[:, None]
    outer = (a[:, :, None] * c[:, None, :]).reshape(-1, 4)
    count = np.count_nonzero((lam.imag >= low) & (lam.imag < high))
    edges = np.geomspace(low, high, max(1, int(np.ceil(count / _PIECE_POLES))) + 1)
    s = np.concatenate([_piece_seeds(lam, a, c, outer, d, lo, hi)
                        for lo, hi in zip(edges[:-1], edges[1:], strict=True)])
    active = np.arange(s.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(iterations):
            step = 1.0 / _characteristic_log_slope(s[active], lam, outer, d)
            s[active] -= step
            # an estimate stops once its step is at rounding (NaN: it landed on a pole)
            active = active[np.abs(step) > 1e-15 * np.abs(s[active])]
            if not active.size:
                break
        step = 1.0 / _characteristic_log_slope(s, lam, outer, d)
    converged = np.isfinite(s) & (np.abs(step) <= 1e-12 * np.abs(s))
    gap = np.abs(s[:, None] - lam[None, :])
    nearest = gap.argmin(axis=1)
    converged &= gap[np.arange(s.size), nearest] >= 1e-6 * np.abs(lam[nearest].real)
    s = s[converged & (s.imag >= low) & (s.imag < high)]
    s = s[np.argsort(s.imag)]
    return s[~_found_before(s, 1e-10 * np.abs(s))]


def _wheel_sums(z: np.ndarray, poles: np.ndarray, flat: np.ndarray, chunk: int = 16):
    """Σ_k z C_k/(z − λ_k) and its derivative −Σ_k λ_k C_k/(z − λ_k)² (z (…,), C_k flattened
    (pole, 4)) as (…, 2, 2) stacks, in chunks of ``chunk`` z so the Cauchy rows stay in cache."""
    y = np.empty((z.size, 4), dtype=complex)
    dy = np.empty((z.size, 4), dtype=complex)
    p = np.empty((min(chunk, z.size), poles.size), dtype=complex)
    q = np.empty_like(p)
    negative = -poles                    # −λ_k: (−λ_k P_k) P_k = −(λ_k P_k) P_k exactly
    for start in range(0, z.size, chunk):
        part = z[start:start + chunk]
        pp, qq = p[:part.size], q[:part.size]
        np.subtract(part[:, None], poles[None, :], out=pp)
        np.divide(1.0, pp, out=pp)
        np.multiply(part[:, None], pp, out=qq)
        np.matmul(qq, flat, out=y[start:start + part.size])
        np.multiply(negative[None, :], pp, out=qq)
        qq *= pp
        np.matmul(qq, flat, out=dy[start:start + part.size])
    return y.reshape(-1, 2, 2), dy.reshape(-1, 2, 2)


def _found_before(s: np.ndarray, tolerance: np.ndarray) -> np.ndarray:
    """Whether each of the roots ``s`` (sorted by imaginary part) lies within its
    ``tolerance`` of an earlier one: only the earlier roots within that tolerance in
    imaginary part are compared."""
    first = np.searchsorted(s.imag, s.imag - tolerance, side="left")
    behind = np.arange(s.size) - first
    twin = np.zeros(s.size, bool)
    for k in range(1, behind.max(initial=0) + 1):
        j = np.flatnonzero(behind >= k)
        twin[j[np.abs(s[j] - s[j - k]) <= tolerance[j]]] = True
    return twin


def coupled_poles(mob: xr.Dataset, model: str, track_mobility, lower: float, upper: float,
                  window: float = 2.0 ** (1.0 / 3.0), iterations: int = 30) -> np.ndarray:
    """Poles (rad/s) of the wheel coupled to rail and contact in [lower, upper] (Hz): the
    roots of det[Y_w(s) + Y_t(ω)] = 0 (eq. 30's matrix; ``track_mobility(f)`` gives the rail
    plus contact mobility Y_t (freq, 2, 2) at real frequencies f).

    Where the contact spring dominates Y_t (high frequencies) the coupled resonances are as
    sharp as the wheel's own modes but shifted from them, so a frequency rule built from the
    wheel's poles alone would miss them. Per frequency window [f_a, f_b] (ratio ``window``)
    Y_t is frozen at the window centre; the poles above r f_b (r the window ratio; the
    conjugate poles) and the weakly coupled ones (whose coupled pole stays within a tenth of
    their half-width) are lumped into a constant, every other pole below r f_b is explicit
    (a strongly coupled mode may move far: a contact spring raises it by hundreds of Hz);
    roots within half a window beyond the window are kept;
    each C_k is of rank one (a_k b_kᵀ), so Y(s) = D + Σ λ_k a_k b_kᵀ/(s − λ_k) and its zeros
    are the eigenvalues of Λ − B D⁻¹ A (a state-space realisation; above ``_DIRECT_POLES``
    explicit poles found in pieces, :func:`_window_zeros`). Newton's method on det Y(s) with
    the full Y_w and Y_t continued to first order off the real axis (Y_t(iω + x) ≈ Y_t(iω) +
    x dY_t/d(iω)) refines each root until its step is below ``_ROOT_STEP`` of its half-width
    |Re s| (at most ``iterations`` steps): the continuation makes the iteration converge
    linearly, in 4–16 steps. The roots found by two overlapping windows then coincide and
    one of each pair within ``_ROOT_MERGE`` half-widths is kept.
    """
    poles, residues = _contact_terms(mob, model)
    inv_mass = mob["rigid_body_inverse_mass"].values.reshape(2, 2).astype(complex)
    big = np.abs(residues).reshape(-1, 4).argmax(axis=1)
    i, j = np.divmod(big, 2)
    k = np.arange(poles.size)
    pivot = residues[k, i, j]
    ok = np.abs(pivot) > 0
    a = np.where(ok[:, None], residues[k, :, j], 0.0)                       # (pole, 2)
    b = np.where(ok[:, None], residues[k, i, :] / np.where(ok, pivot, 1.0)[:, None], 0.0)
    freq = poles.imag / (2 * np.pi)
    edges = np.geomspace(lower, upper, max(2, int(np.ceil(np.log(upper / lower)
                                                          / np.log(window)))) + 1)
    y_centres = track_mobility(np.sqrt(edges[:-1] * edges[1:]))
    flat = residues.reshape(-1, 4)
    shift_factor = (b[:, :, None] * a[:, None, :]).reshape(-1, 4)     # b_kᵀ X a_k = (b_k a_kᵀ)·X
    roots = []
    for w, (fa, fb) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        centre = np.sqrt(fa * fb)
        s0 = 2j * np.pi * centre
        near = ok & (freq >= 0) & (freq <= fb * window)
        if not near.any():
            continue
        d = ((s0 / (s0 - poles)) @ flat).reshape(2, 2) + inv_mass / s0 + y_centres[w]
        d_inv = _inv2(d)
        if not np.all(np.isfinite(d_inv)):
            continue
        # weakly coupled poles (root within a tenth of their half-width of the free pole)
        # stay lumped in D: their coupled poles are the free ones
        shift = np.abs(poles * (shift_factor @ d_inv.reshape(4)))
        near &= shift > 0.1 * np.abs(poles.real)
        if not near.any():
            continue
        d = d - ((s0 / (s0 - poles[near]) - 1.0) @ residues[near].reshape(-1, 4)).reshape(2, 2)
        lam = poles[near]
        # windows overlap by half a window each side: a root whose frozen-track estimate falls
        # just outside its window is still found (duplicates are merged after Newton)
        low, high = 2 * np.pi * fa / np.sqrt(window), 2 * np.pi * fb * np.sqrt(window)
        if lam.size > _DIRECT_POLES:
            roots.append(_window_zeros(lam, a[near], b[near], d, low, high))
            continue
        values = np.linalg.eigvals(np.diag(lam) - b[near] @ np.linalg.inv(d)
                                   @ (a[near] * lam[:, None]).T)
        roots.append(values[(values.imag >= low) & (values.imag < high)])
    if not roots:
        return np.empty(0, complex)
    s = np.concatenate(roots)

    def det_and_slope(z):
        # det Y(z) and its derivative: Y_w exactly (Y_w' = −Σ λ_k C_k/(z − λ_k)² − M/z²), Y_t
        # continued off the real axis to first order, Y_t(iω + x) ≈ Y_t(iω) + x dY_t/d(iω)
        f = np.clip(z.imag / (2 * np.pi), lower, upper)
        df = 1e-6 * f
        y_t = track_mobility(np.concatenate([f, f + df, f - df]))
        y_t, slope = y_t[:f.size], ((y_t[f.size:2 * f.size] - y_t[2 * f.size:])
                                    / (2j * np.pi * 2 * df)[:, None, None])
        with np.errstate(divide="ignore", invalid="ignore"):
            y, dy = _wheel_sums(z, poles, flat)
            y = y + inv_mass / z[:, None, None]
            dy = dy - inv_mass / (z * z)[:, None, None] + slope
            y = y + y_t + z.real[:, None, None] * slope
        return _det2(y, dy)

    s = s[np.isfinite(s)]
    moving = np.ones(s.size, bool)
    for _ in range(iterations):
        if not moving.any():
            break
        z = s[moving]
        value, slope = det_and_slope(z)
        good = np.isfinite(value) & np.isfinite(slope) & (slope != 0)
        new = z - np.where(good, value / np.where(good, slope, 1.0), 0.0)
        # a root never crosses to the unstable side: there, halve its damping instead
        new = np.where(new.real < 0, new, 0.5 * z.real + 1j * new.imag)
        s[moving] = new
        moving[moving] = np.abs(new - z) > np.maximum(_ROOT_STEP * np.abs(new.real),
                                                      1e-12 * np.abs(new))
    # an eigenvalue of the realisation on a free pole that does not couple (a degenerate pair,
    # e.g. ±n of the nonrotating wheel, leaves one combination uncoupled) is a pole of det Y,
    # where Newton's steps are as small as at a root: such values, within 1e-3 of the pole's
    # half-width from a free pole and with |det Y| falling away from them, are dropped
    s = s[np.isfinite(s)]
    nearest = np.abs(s[:, None] - poles[None, :]).argmin(axis=1) if poles.size else []
    on_pole = (np.abs(s - poles[nearest]) < 1e-3 * np.abs(poles[nearest].real)
               if poles.size else np.zeros(s.size, bool))
    if on_pole.any():
        here, _ = det_and_slope(s[on_pole])
        away, _ = det_and_slope(s[on_pole] + 1j * np.abs(s[on_pole].real))
        on_pole[on_pole] = ~(np.abs(here) < np.abs(away))
    s = s[~on_pole]
    s = s[np.isfinite(s) & (s.real < 0) & (s.imag >= 2 * np.pi * lower)
          & (s.imag <= 2 * np.pi * upper)]
    s = s[np.lexsort((s.real, s.imag))]
    return s[~_found_before(s, _ROOT_MERGE * np.abs(s.real))]
