"""Meshes: exact swept volume, closed outward boundary, node sets, determinism, contract."""

from pathlib import Path

import numpy as np
import pytest

from rollnoise import datasets
from rollnoise.geometry import EDGE_TAGS, GeometryError, Profile, load_profile
from rollnoise.mesh import build_mesh

WHEELS = Path(__file__).resolve().parents[1] / "config" / "wheels"
SIZE = 0.01


@pytest.fixture(scope="module")
def wheels():
    """The three wheel profiles and their 1 cm meshes (built once for this module)."""
    out = {}
    for name in ("straight_web", "curved_web", "wheelset"):
        profile = load_profile(WHEELS / f"{name}.yaml")
        out[name] = (profile, build_mesh(profile, SIZE))
    return out


# --- independent references -------------------------------------------------------------------

def polygon_moments(pts):
    """Exact area and first moment about the axis, ∫dA and ∫r dA, of a polygon (shoelace)."""
    r, z = np.asarray(pts, float).T
    r1, z1 = np.roll(r, -1), np.roll(z, -1)
    cross = r * z1 - r1 * z
    return 0.5 * cross.sum(), (r + r1) @ cross / 6.0


def _quad8(xi, eta):
    """Serendipity shape functions and their (xi, eta) derivatives at one point."""
    c = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float)
    n, dn = np.zeros(8), np.zeros((8, 2))
    for i, (a, b) in enumerate(c):
        n[i] = 0.25 * (1 + a * xi) * (1 + b * eta) * (a * xi + b * eta - 1)
        dn[i] = [0.25 * a * (1 + b * eta) * (2 * a * xi + b * eta),
                 0.25 * b * (1 + a * xi) * (a * xi + 2 * b * eta)]
    for i, (a, b) in enumerate([(0, -1), (1, 0), (0, 1), (-1, 0)], start=4):
        if a == 0:
            n[i] = 0.5 * (1 - xi**2) * (1 + b * eta)
            dn[i] = [-xi * (1 + b * eta), 0.5 * b * (1 - xi**2)]
        else:
            n[i] = 0.5 * (1 + a * xi) * (1 - eta**2)
            dn[i] = [0.5 * a * (1 - eta**2), -eta * (1 + a * xi)]
    return n, dn


def _tri6(xi, eta):
    l1, l2, l3 = 1 - xi - eta, xi, eta
    n = np.array([l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), l3 * (2 * l3 - 1),
                  4 * l1 * l2, 4 * l2 * l3, 4 * l3 * l1])
    dl = np.array([[-1, -1], [1, 0], [0, 1]], float)
    dn = np.array([(4 * l1 - 1) * dl[0], (4 * l2 - 1) * dl[1], (4 * l3 - 1) * dl[2],
                   4 * (l1 * dl[1] + l2 * dl[0]), 4 * (l2 * dl[2] + l3 * dl[1]),
                   4 * (l3 * dl[0] + l1 * dl[2])])
    return n, dn


def fe_moments(mesh):
    """∫dA and ∫r dA from the isoparametric elements with Gauss quadrature (3x3 / 6-point)."""
    conn = mesh["connectivity"].values
    r, z = mesh["r"].values[conn], mesh["z"].values[conn]
    if conn.shape[1] == 8:
        g, w = np.polynomial.legendre.leggauss(3)
        points = [(a, b, wa * wb) for a, wa in zip(g, w, strict=True)
                  for b, wb in zip(g, w, strict=True)]
        shape = _quad8
    else:
        a, b = 0.445948490915965, 0.091576213509771
        wa, wb = 0.223381589678011 / 2, 0.109951743655322 / 2
        points = [(a, a, wa), (1 - 2 * a, a, wa), (a, 1 - 2 * a, wa),
                  (b, b, wb), (1 - 2 * b, b, wb), (b, 1 - 2 * b, wb)]
        shape = _tri6
    area = moment = 0.0
    for xi, eta, weight in points:
        n, dn = shape(xi, eta)
        jac = np.stack([np.stack([r @ dn[:, 0], z @ dn[:, 0]], -1),
                        np.stack([r @ dn[:, 1], z @ dn[:, 1]], -1)], -2)
        det = np.linalg.det(jac)
        assert np.all(det > 0), "element inverted or clockwise"
        area += weight * det.sum()
        moment += weight * (det * (r @ n)).sum()
    return area, moment


def inside(pts, q):
    """Ray-casting point-in-polygon test, vectorised over query points q (m, 2)."""
    a, b = np.asarray(pts), np.roll(pts, -1, axis=0)
    qr, qz = q[:, None, 0], q[:, None, 1]
    straddle = (a[None, :, 1] > qz) != (b[None, :, 1] > qz)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_cross = a[None, :, 0] + (qz - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / \
            (b[None, :, 1] - a[None, :, 1])
    return np.sum(straddle & (qr < r_cross), axis=1) % 2 == 1


# --- the three wheels at 1 cm ---------------------------------------------------------------

@pytest.mark.parametrize("name", ["straight_web", "curved_web", "wheelset"])
def test_swept_volume_is_exact(wheels, name):
    profile, mesh = wheels[name]
    area, moment = polygon_moments(profile.vertices)
    fe_area, fe_moment = fe_moments(mesh)
    assert fe_area == pytest.approx(area, rel=1e-10)
    assert 2 * np.pi * fe_moment == pytest.approx(2 * np.pi * moment, rel=1e-10)


@pytest.mark.parametrize("name", ["straight_web", "curved_web", "wheelset"])
def test_boundary_closed_counter_clockwise_outward(wheels, name):
    profile, mesh = wheels[name]
    r, z = mesh["r"].values, mesh["z"].values
    bnd = mesh["boundary_edges"].values
    np.testing.assert_array_equal(bnd[:, 1], np.roll(bnd[:, 0], -1))        # closed chain
    assert bnd[0, 0] == int(np.argmin(np.hypot(r - profile.vertices[0, 0],
                                               z - profile.vertices[0, 1])))
    chain = bnd[:, [0, 2]].ravel()                                          # start, middle
    area, _ = polygon_moments(np.column_stack([r[chain], z[chain]]))
    assert area > 0
    assert area == pytest.approx(polygon_moments(profile.vertices)[0], rel=1e-12)
    # middle nodes at segment midpoints; every boundary node on the profile outline
    np.testing.assert_allclose(r[bnd[:, 2]], 0.5 * (r[bnd[:, 0]] + r[bnd[:, 1]]), atol=1e-14)
    np.testing.assert_allclose(z[bnd[:, 2]], 0.5 * (z[bnd[:, 0]] + z[bnd[:, 1]]), atol=1e-14)
    # outward normal (dz, -dr)/ds: a step along it leaves the polygon, against it stays inside
    dr, dz = r[bnd[:, 1]] - r[bnd[:, 0]], z[bnd[:, 1]] - z[bnd[:, 0]]
    normal = np.column_stack([dz, -dr]) / np.hypot(dr, dz)[:, None]
    mid = np.column_stack([r[bnd[:, 2]], z[bnd[:, 2]]])
    step = 1e-6 * profile.size
    assert not inside(profile.vertices, mid + step * normal).any()
    assert inside(profile.vertices, mid - step * normal).all()
    # every boundary node is on the outline, every interior node is not
    on = np.zeros(len(r), bool)
    on[bnd.ravel()] = True
    a, b = profile.edges()
    p = np.column_stack([r, z])
    d = b - a
    t = np.clip(np.einsum("nkc,kc->nk", p[:, None] - a, d) / np.sum(d * d, 1), 0, 1)
    dist = np.linalg.norm(p[:, None] - (a + t[..., None] * d), axis=2).min(axis=1)
    assert dist[on].max() < 1e-12 * profile.size
    assert dist[~on].min() > 1e-9 * profile.size


@pytest.mark.parametrize("name", ["straight_web", "curved_web", "wheelset"])
def test_elements_counter_clockwise_straight_and_within_size(wheels, name):
    _, mesh = wheels[name]
    assert mesh.attrs["element_type"] == "quad8"                     # quads are preferred
    conn = mesh["connectivity"].values
    r, z = mesh["r"].values[conn], mesh["z"].values[conn]
    nxt = [1, 2, 3, 0]
    corner_area = 0.5 * np.sum(r[:, :4] * z[:, nxt] - r[:, nxt] * z[:, :4], axis=1)
    assert np.all(corner_area > 0)
    # mid-side node i+4 at the midpoint of corners i, i+1 (straight sides)
    np.testing.assert_allclose(r[:, 4:], 0.5 * (r[:, :4] + r[:, nxt]), atol=1e-14)
    np.testing.assert_allclose(z[:, 4:], 0.5 * (z[:, :4] + z[:, nxt]), atol=1e-14)
    edge = np.hypot(r[:, nxt] - r[:, :4], z[:, nxt] - z[:, :4])
    assert edge.max() <= SIZE * (1 + 1e-9)
    assert edge.max() == pytest.approx(mesh.attrs["max_edge_length"], rel=1e-12)
    assert np.array_equal(np.unique(conn), np.arange(mesh.sizes["node"]))   # no orphan node


@pytest.mark.parametrize("name, z_contact", [("straight_web", 0.070), ("curved_web", 0.070),
                                             ("wheelset", 0.750)])
def test_node_sets_and_output_points(wheels, name, z_contact):
    profile, mesh = wheels[name]
    r, z = mesh["r"].values, mesh["z"].values
    c = mesh.attrs["contact_node"]
    assert (r[c], z[c]) == pytest.approx((0.435, z_contact), abs=1e-12)
    assert mesh.attrs["r0"] == 0.435
    assert mesh["tread"].values[c] == 1
    w = mesh.attrs["web_centre_node"]
    assert (r[w], z[w]) == pytest.approx(profile.web_centre_point, abs=1e-12)
    assert mesh["web_face"].values[w] == 1
    for mask in ("tread", "rim_face", "web_face"):
        assert mesh[mask].values.sum() > 0, mask
        assert mesh[mask].dtype == np.int8
    tread = mesh["tread"].values.astype(bool)
    assert r[tread].min() > 0.43                          # tread and flange top only
    web = mesh["web_face"].values.astype(bool)
    assert 0.13 <= r[web].min() and r[web].max() <= 0.37
    clamped = mesh["clamped"].values.astype(bool)
    axis = mesh["axis"].values.astype(bool)
    if name == "wheelset":
        assert clamped.sum() == 0
        assert np.all(r[axis] == 0.0) and np.all(r[~axis] > 0)
        assert z[axis].min() == pytest.approx(-1.09) and z[axis].max() == pytest.approx(1.09)
        # nodes on the axis are spaced by at most one element (a quadratic edge = 3 nodes)
        assert np.diff(np.sort(z[axis])).max() <= SIZE / 2 * (1 + 1e-9)
    else:
        assert axis.sum() == 0
        assert np.allclose(r[clamped], 0.100, atol=1e-14)            # the bore, whole length
        assert np.ptp(z[clamped]) == pytest.approx(0.175, abs=1e-12)
        n_bore = int(np.ceil(0.175 / SIZE))
        assert clamped.sum() >= 2 * n_bore + 1


def test_contract_labels_flags_and_round_trip(wheels, tmp_path):
    _, mesh = wheels["straight_web"]
    assert set(mesh.data_vars) >= {"r", "z", "connectivity", "boundary_edges", "edge_tag",
                                   "clamped", "tread", "rim_face", "web_face", "axis"}
    assert mesh["connectivity"].dims == ("element", "local_node")
    assert mesh["boundary_edges"].dims == ("edge", "edge_node") and mesh.sizes["edge_node"] == 3
    for key in ("name", "r0", "contact_node", "web_centre_node", "max_size", "element_type"):
        assert key in mesh.attrs, key
    flags = mesh["edge_tag"].attrs
    assert flags["flag_meanings"].split() == list(EDGE_TAGS)
    np.testing.assert_array_equal(flags["flag_values"], np.arange(len(EDGE_TAGS)))
    used = {EDGE_TAGS[i] for i in np.unique(mesh["edge_tag"].values)}
    assert used == {"tread", "flange", "rim_face", "web_face", "hub", "bore", "other"}
    back = datasets.read(datasets.write(mesh, tmp_path / "mesh.nc", {"mesh": {"max_size": SIZE}}))
    for var in mesh.data_vars:
        np.testing.assert_array_equal(back[var].values, mesh[var].values)
    assert back.attrs["contact_node"] == mesh.attrs["contact_node"]


# --- determinism, polygons, errors, quietness -----------------------------------------------

def test_same_input_gives_identical_mesh(wheels):
    profile, first = wheels["curved_web"]
    second = build_mesh(load_profile(WHEELS / "curved_web.yaml"), SIZE)
    assert first.identical(second)


def test_polygon_contact_point_inside_an_edge_becomes_a_node_and_volume_is_exact():
    # an L-shaped section touching the axis; clockwise input; points inside edges
    pts = [[0.0, 0.0], [0.0, 0.05], [0.2, 0.05], [0.2, 0.03], [0.05, 0.03], [0.05, 0.0]]
    profile = Profile.from_polygon(pts, contact_point=[0.2, 0.0437],
                                   web_centre_point=[0.123, 0.05], clamped_edges=[4])
    mesh = build_mesh(profile, 0.007)
    r, z = mesh["r"].values, mesh["z"].values
    for attr, point in (("contact_node", (0.2, 0.0437)), ("web_centre_node", (0.123, 0.05))):
        i = mesh.attrs[attr]
        assert (r[i], z[i]) == pytest.approx(point, abs=1e-14)
    area, moment = polygon_moments(profile.vertices)
    fe_area, fe_moment = fe_moments(mesh)
    assert fe_moment == pytest.approx(moment, rel=1e-10)
    assert fe_area == pytest.approx(area, rel=1e-10)
    axis = mesh["axis"].values.astype(bool)
    assert axis.sum() > 0 and np.all(r[axis] == 0.0)
    assert np.all(r[~axis] > 0)
    clamped = mesh["clamped"].values.astype(bool)        # input edge 4: (0.05,0.03)-(0.05,0)
    (c,) = profile.clamped_edges
    a, b = profile.vertices[c], profile.vertices[(c + 1) % 6]
    assert {tuple(a), tuple(b)} == {(0.05, 0.03), (0.05, 0.0)}
    cross = (b[0] - a[0]) * (z[clamped] - a[1]) - (b[1] - a[1]) * (r[clamped] - a[0])
    assert clamped.sum() > 2 and np.abs(cross).max() < 1e-14


def test_annular_plate_polygon_meshes():
    """The thin annular plate of the FE validation: 5 mm thick, meshed at 5 mm."""
    plate = Profile.from_polygon([[0.1, 0.0], [0.4, 0.0], [0.4, 0.005], [0.1, 0.005]],
                                 clamped_edges=[3], contact_point=[0.4, 0.0025])
    mesh = build_mesh(plate, 0.005)
    area, moment = polygon_moments(plate.vertices)
    assert fe_moments(mesh)[1] == pytest.approx(moment, rel=1e-10)
    assert mesh.attrs["max_edge_length"] <= 0.005 * (1 + 1e-9)


@pytest.mark.parametrize("size, words", [(0.5, "larger than the part"), (0.0, "positive"),
                                         (-1.0, "positive"), (1e-6, "would give")])
def test_bad_mesh_size_raises_clear_error(size, words):
    square = Profile.from_polygon([[0.1, 0.0], [0.3, 0.0], [0.3, 0.2], [0.1, 0.2]])
    with pytest.raises(GeometryError, match=f"mesh.max_size.*{words}"):
        build_mesh(square, size)


def test_gmsh_prints_nothing_and_is_finalized_on_error(capfd, monkeypatch):
    import gmsh

    from rollnoise import mesh as mesh_module

    square = Profile.from_polygon([[0.1, 0.0], [0.3, 0.0], [0.3, 0.2], [0.1, 0.2]])
    build_mesh(square, 0.02)
    out, err = capfd.readouterr()
    assert out == "" and err == ""

    def boom(*args, **kwargs):
        raise RuntimeError("injected")

    monkeypatch.setattr(mesh_module, "_extract", boom)
    with pytest.raises(RuntimeError, match="injected"):
        build_mesh(square, 0.02)
    assert not gmsh.isInitialized()


def test_plot_mesh_draws_elements_tags_and_points_in_mm(wheels):
    from matplotlib.collections import LineCollection, PolyCollection

    from rollnoise.plots.mesh import plot_mesh

    _, mesh = wheels["straight_web"]
    fig = plot_mesh(mesh)
    (ax,) = fig.axes
    polys = [c for c in ax.collections if isinstance(c, PolyCollection)
             and not isinstance(c, LineCollection)]
    lines = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(polys) == 1 and len(polys[0].get_paths()) == mesh.sizes["element"]
    assert {c.get_label() for c in lines} == {EDGE_TAGS[i] for i in np.unique(mesh["edge_tag"])}
    assert sum(len(c.get_segments()) for c in lines) == mesh.sizes["edge"]
    assert ax.get_aspect() == 1.0
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x0 <= 1e3 * mesh["z"].min() and x1 >= 1e3 * mesh["z"].max()       # z in mm
    assert y0 <= 1e3 * mesh["r"].min() and y1 >= 1e3 * mesh["r"].max()       # r in mm
    c = mesh.attrs["contact_node"]
    marked = [ln.get_xydata()[0] for ln in ax.lines]
    assert any(np.allclose(p, [1e3 * mesh["z"][c], 1e3 * mesh["r"][c]]) for p in marked)
