"""Axi-harmonic boundary-element radiation of an axisymmetric body (the wheel), per harmonic n.

Formulation (``docs/bem.md``; Juhl 1993). Time factor e^{+iωt}, k = ω/c0, G = e^{−ikR}/(4πR),
normal n out of the body into the air. On the generator curve Γ in the (r, z) half-plane the
harmonic-n pressure p_n and normal velocity v_n (field ∝ e^{inθ}) satisfy, for a collocation
ring x (docs/bem.md, "Boundary integral equation"),

    C(x) p_n(x) − ∫_Γ H_n(x; y) p_n(y) r′ ds′ = −∫_Γ G_n(x; y) q_n(y) r′ ds′,   q_n = −ikρ0c0 v_n,

with the ring kernels G_n = ∫₀^{2π} e^{−ikR} cos nφ /(4πR) dφ and H_n = ∂G_n/∂n′. C(x) comes
from the static identity C = 1 + ∫ H_0^s r′ds′ with the same quadrature (0.5 on smooth parts,
other values at corners, 0 inside the body). Irregular frequencies are removed by CHIEF rows
(C = 0 at interior rings) and a least-squares (QR) solve. The power comes from the far field,

    F_n(ϑ) = ½ ∫_Γ [p_n ∂E/∂n′ − E q_n] r′ ds′,  E = iⁿ J_n(kr′ sinϑ) e^{ikz′cosϑ},
    W = (π/ρ0c0) ∫₀^π |F_n|² sinϑ dϑ                    (docs/bem.md, "Sound power"),

which is positive by construction and free of the cancellation of the surface route at σ ≪ 1.

Discretisation: quadratic 3-node isoparametric line elements (local nodes start, middle, end at
ξ = −1, 0, 1), collocation at the nodes, pressure nodal (continuous), normal velocity element-wise
(``(element, 3)``, discontinuous at corners). Kernels for all n at once: one Gauss–Legendre rule in
φ ∈ [0, π] for the full integrand as a matrix product, plus the n-independent closed-form static
n = 0 correction (elliptic integrals), so the quadrature only sees bounded residuals. The
logarithmic singularity along Γ and near-singular element pairs (distance < ``near_factor``
element lengths, e.g. the opposite faces of a thin web) use a split at the nearest point with the
cubic map ξ = ξ* + (±1 − ξ*)u³. Nodes on the axis r = 0 need no special treatment: for n ≥ 1 every
kernel vanishes there, the row reduces to C p = 0, and v_n must be 0 there.

The loop over frequencies is a Python loop (each frequency is one dense BEM problem); everything
inside it is vectorised over collocation rows, elements and quadrature points in bounded chunks.
What does not depend on k (quadrature points and weights, special pairs, static kernels, C_static)
is computed once per :class:`RadiationProblem` (:func:`element_quadrature`).

Modules, one job each: :mod:`~rollnoise.radiation.elements` (quadratic line elements, their
points and lengths; Gauss–Legendre rules from :mod:`rollnoise.gauss`),
:mod:`~rollnoise.radiation.kernels` (ring kernels and Bessel functions),
:mod:`~rollnoise.radiation.solver` (quadrature of element pairs, operators, CHIEF, far field,
:class:`RadiationProblem`), :mod:`~rollnoise.radiation.boundary` (the wheel's boundary from its
mesh), :mod:`~rollnoise.radiation.wheel` (the rule's driver, :func:`wheel_radiation`) and
:mod:`~rollnoise.radiation.table` (a user's efficiency table). Their public names are
importable from ``rollnoise.radiation``.
"""

from rollnoise.gauss import gauss_legendre  # noqa: F401
from rollnoise.radiation.boundary import (  # noqa: F401
    AXIAL_TAGS,
    RADIAL_TAGS,
    RIGID_TAGS,
    boundary_from_mesh,
    modal_normal_shapes,
    surface_area,
    surface_mask,
)
from rollnoise.radiation.elements import (  # noqa: F401
    Boundary,
    as_boundary,
    boundary_from_polyline,
    element_lengths,
    element_points,
    shape_functions,
)
from rollnoise.radiation.kernels import (  # noqa: F401
    PHI_FACTOR,
    bessel_j_orders,
    phi_points,
    ring_kernels,
    static_ring_kernels,
)
from rollnoise.radiation.solver import (  # noqa: F401
    AIR_DENSITY,
    SOUND_SPEED,
    RadiationProblem,
    RadiationResult,
    chief_points,
    default_chief_count,
    element_quadrature,
    far_field,
    incidence,
    integral_operators,
    nodal_to_elementwise,
    radiated_power,
    radiation_efficiency,
    section_area,
    surface_mean_square,
)
from rollnoise.radiation.table import (  # noqa: F401
    read_efficiency_table,
)
from rollnoise.radiation.wheel import (  # noqa: F401
    third_octave_centres,
    wheel_radiation,
)
