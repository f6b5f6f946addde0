"""Gauss–Legendre rules: the one helper of the FE integration (rollnoise.fe), the frequency
quadrature (rollnoise.quadrature) and the boundary elements (rollnoise.radiation)."""

from __future__ import annotations

from functools import cache

import numpy as np


@cache
def gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights on [−1, 1] (cached; read-only arrays)."""
    x, w = np.polynomial.legendre.leggauss(int(order))
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w
