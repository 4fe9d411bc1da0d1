"""Chebyshev-Lobatto spectral tools on one interval: nodes, differentiation, quadrature, coefficients.

Everything is cached per node count; the node order is ascending (from -1 to +1).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as C


@lru_cache(maxsize=64)
def lobatto(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Nodes ``x`` (ascending, in [-1, 1]), first-derivative matrix ``D``, Clenshaw-Curtis weights
    ``w`` and the values-to-coefficients matrix ``V_inv`` for ``n`` Chebyshev-Lobatto points."""
    if n < 3:
        raise ValueError(f"n = {n} Chebyshev nodes: need at least 3")
    k = np.arange(n)
    x = -np.cos(np.pi * k / (n - 1))
    c = np.ones(n)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** k
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(n))
    D -= np.diag(D.sum(axis=1))
    V = C.chebvander(x, n - 1)
    V_inv = np.linalg.inv(V)
    # Clenshaw-Curtis weights: integrate each Chebyshev polynomial exactly.
    moments = np.zeros(n)
    even = np.arange(0, n, 2)
    moments[even] = 2.0 / (1.0 - even**2)
    w = moments @ V_inv
    for a in (x, D, w, V_inv):
        a.setflags(write=False)
    return x, D, w, V_inv


@lru_cache(maxsize=64)
def antiderivative_matrix(n: int) -> np.ndarray:
    """Matrix mapping node values of f to node values of its antiderivative vanishing at x = -1."""
    x = lobatto(n)[0]
    A = C.chebvander(x, n) @ antiderivative_coefficients(n)
    A.setflags(write=False)
    return A


@lru_cache(maxsize=64)
def integration_matrix(n: int) -> np.ndarray:
    """(n + 1) x n matrix mapping Chebyshev coefficients to those of the antiderivative vanishing at
    x = -1: int T_0 = T_1, int T_1 = T_2 / 4, int T_j = T_{j+1} / (2 (j+1)) - T_{j-1} / (2 (j-1))."""
    B = np.zeros((n + 1, n))
    B[1, 0] = 1.0
    if n > 1:
        B[2, 1] = 0.25
    j = np.arange(2, n)
    B[j + 1, j] = 1.0 / (2.0 * (j + 1))
    B[j - 1, j] -= 1.0 / (2.0 * (j - 1))
    signs = (-1.0) ** np.arange(n + 1)
    B[0] = -(signs[1:] @ B[1:])
    B.setflags(write=False)
    return B


def coefficients(values: np.ndarray) -> np.ndarray:
    """Chebyshev coefficients of the interpolant through values at the ascending Lobatto nodes."""
    values = np.asarray(values, dtype=float)
    return lobatto(values.shape[-1])[3] @ values


def resample(values: np.ndarray, n_new: int) -> np.ndarray:
    """Values of the interpolant at ``n_new`` Lobatto nodes (spectral interpolation)."""
    x_new = lobatto(n_new)[0]
    return C.chebval(x_new, coefficients(values))


@lru_cache(maxsize=64)
def antiderivative_coefficients(n: int) -> np.ndarray:
    """Matrix mapping node values of f to the n + 1 Chebyshev coefficients of its antiderivative
    vanishing at x = -1."""
    A = integration_matrix(n) @ lobatto(n)[3]
    A.setflags(write=False)
    return A


@lru_cache(maxsize=64)
def derivative_matrix(n: int) -> np.ndarray:
    """(n - 1) x n matrix mapping Chebyshev coefficients to those of the derivative:
    d_k = (2 / c_k) sum_{j > k, j - k odd} j a_j with c_0 = 2, c_k = 1 otherwise."""
    k = np.arange(n - 1)[:, None]
    j = np.arange(n)[None, :]
    D = np.where((j > k) & ((j - k) % 2 == 1), 2.0 * j, 0.0)
    D[0] *= 0.5
    D.setflags(write=False)
    return D


@lru_cache(maxsize=64)
def refinement(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Matrices mapping node values at n Lobatto nodes to the interpolant's values and second
    derivative at 2n Lobatto nodes."""
    x_fine = lobatto(2 * n)[0]
    V_inv = lobatto(n)[3]
    value = C.chebvander(x_fine, n - 1) @ V_inv
    second = derivative_matrix(n - 1) @ derivative_matrix(n)
    curvature = C.chebvander(x_fine, n - 3) @ second @ V_inv
    for a in (value, curvature):
        a.setflags(write=False)
    return value, curvature
