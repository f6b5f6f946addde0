"""The rail's cross-section for the rail-radiation stage: a closed polygon with a tag per
edge, read from a CSV (``y_m,z_m,tag``) and checked, and the parse-time checks of config
``rail_radiation`` (profile, radiating tags, wavenumber ratios). Light on purpose (numpy only):
the Snakefile runs these checks when it loads; the boundary-element model is
:mod:`rollnoise.rail_radiation`."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from rollnoise.config import ConfigError

#: the default rail section and its tags (config/rails/60E1.csv)
DEFAULT_PROFILE = "config/rails/60E1.csv"
PROFILE_TAGS = ("head", "web", "foot", "foot_underside")
#: β = k_x/k of the default table: radiating 0 … 0.99 and a few subsonic values (σ = 0)
DEFAULT_WAVENUMBER_RATIOS = (0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.99,
                             1.01, 1.2, 1.5, 2.0)
#: β closer than this to 1 is refused (κ → 0: the 2-D problem degenerates)
SONIC_GAP = 1e-3


class ProfileError(ConfigError):
    """A rail profile (polygon, tags) is invalid; the message names the file and the fix."""


def signed_area(vertices) -> float:
    """Shoelace area ½ Σ (y_i z_{i+1} − y_{i+1} z_i) of a closed polygon (> 0 counter-clockwise)."""
    v = np.asarray(vertices, float)
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))


def _segments_cross(a, b, c, d) -> np.ndarray:
    """Proper crossings of segments a-b with c-d (broadcast arrays (..., 2))."""
    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))
    return (orient(a, b, c) * orient(a, b, d) < 0) & (orient(c, d, a) * orient(c, d, b) < 0)


def check_profile(vertices, tags, source: str = "profile") -> None:
    """Raise :class:`ProfileError` for a polygon that cannot be a rail section: fewer than 3
    vertices, non-finite coordinates, a zero-length edge, crossing edges, or zero area."""
    v = np.asarray(vertices, float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise ProfileError(f"{source}: a section needs at least 3 vertices (y_m, z_m); got "
                           f"{v.shape[0] if v.ndim == 2 else 0}")
    if len(tags) != v.shape[0]:
        raise ProfileError(f"{source}: one tag per vertex (the edge to the next vertex); got "
                           f"{len(tags)} tags for {v.shape[0]} vertices")
    if not np.all(np.isfinite(v)):
        raise ProfileError(f"{source}: vertex coordinates must be finite numbers (m)")
    w = np.roll(v, -1, axis=0)
    length = np.hypot(*(w - v).T)
    if np.any(length < 1e-9):
        i = int(np.argmin(length))
        raise ProfileError(f"{source}: vertices {i} and {(i + 1) % len(v)} coincide (a "
                           f"zero-length edge); remove the repeated vertex")
    n = len(v)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))                      # neighbours share a vertex
    cross = _segments_cross(v[i[keep]], w[i[keep]], v[j[keep]], w[j[keep]])
    if np.any(cross):
        a, b = i[keep][cross][0], j[keep][cross][0]
        raise ProfileError(f"{source}: edges {a} and {b} cross; the section outline must be a "
                           f"simple closed polygon")
    if abs(signed_area(v)) < 1e-12:
        raise ProfileError(f"{source}: the polygon has zero area")


def read_profile(path) -> tuple[np.ndarray, list[str]]:
    """Vertices (V, 2) in m and the tag of the edge from each vertex to the next, from a CSV
    with header ``y_m,z_m,tag`` (lines starting with # are comments). Checked by
    :func:`check_profile`; the polygon is returned counter-clockwise (reversed if given
    clockwise, tags following their edges)."""
    path = Path(path)
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and
                 not ln.lstrip().startswith("#")]
    except OSError as exc:
        raise ProfileError(f"{path}: cannot read the rail profile ({exc.strerror})") from None
    rows = list(csv.DictReader(lines))
    if not rows or not {"y_m", "z_m", "tag"} <= set(rows[0]):
        raise ProfileError(f"{path}: expected a CSV with the header y_m,z_m,tag")
    try:
        v = np.array([[float(r["y_m"]), float(r["z_m"])] for r in rows])
    except (TypeError, ValueError):
        raise ProfileError(f"{path}: y_m and z_m must be numbers (m)") from None
    tags = [str(r["tag"]).strip() for r in rows]
    if any(not t for t in tags):
        raise ProfileError(f"{path}: every vertex needs a tag (the edge to the next vertex)")
    check_profile(v, tags, str(path))
    if signed_area(v) < 0:                       # clockwise: reverse, edge i-1 -> i keeps tag
        v = v[::-1].copy()
        tags = [tags[(len(tags) - 2 - i) % len(tags)] for i in range(len(tags))]
    return v, tags


def check_rail_radiation(config, source="config") -> None:
    """Parse-time checks of ``config['rail_radiation']`` that the schema cannot express: the
    profile polygon (:func:`read_profile`), the radiating tags against the profile's tags, the
    wavenumber ratios away from 1 (the schema holds the ranges: ratios ≥ 0, ground distances
    > 0). One :class:`ConfigError` naming the config source and key for the first bad value."""
    params = config.get("rail_radiation") or {}
    where = str(source)
    profile = params.get("profile", DEFAULT_PROFILE)
    try:
        _, tags = read_profile(profile)
    except ProfileError as exc:
        raise ProfileError(f"{where}: rail_radiation.profile: {exc}") from None
    have = list(dict.fromkeys(tags))
    for i, tag in enumerate(params.get("radiating_tags", PROFILE_TAGS)):
        if tag not in have:
            raise ProfileError(f"{where}: rail_radiation.radiating_tags[{i}] = '{tag}' is not "
                               f"a tag of {profile}; allowed: {', '.join(have)}")
    for i, beta in enumerate(params.get("wavenumber_ratios", DEFAULT_WAVENUMBER_RATIOS)):
        if abs(float(beta) - 1.0) < SONIC_GAP:
            raise ProfileError(f"{where}: rail_radiation.wavenumber_ratios[{i}] = {beta} is "
                               f"not allowed (the 2-D problem degenerates at k_x = k); allowed: "
                               f"numbers >= 0 at least {SONIC_GAP} away from 1")
