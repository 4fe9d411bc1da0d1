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


def antiderivative_matrix(n: int) -> np.ndarray:
    """Matrix mapping node values of f to node values of its antiderivative vanishing at x = -1."""
    return _antiderivative_matrix(n)


@lru_cache(maxsize=64)
def _antiderivative_matrix(n: int) -> np.ndarray:
    x, _, _, V_inv = lobatto(n)
    # Integrate each basis coefficient vector, then evaluate at the nodes.
    integ = np.zeros((n + 1, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        integ[:, j] = C.chebint(e, lbnd=-1.0)
    Vp = C.chebvander(x, n)
    A = Vp @ integ @ V_inv
    A.setflags(write=False)
    return A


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
    V_inv = lobatto(n)[3]
    integ = np.zeros((n + 1, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        integ[:, j] = C.chebint(e, lbnd=-1.0)
    A = integ @ V_inv
    A.setflags(write=False)
    return A


@lru_cache(maxsize=64)
def refinement(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Matrices mapping node values at n Lobatto nodes to the interpolant's values and second
    derivative at 2n Lobatto nodes."""
    x_fine = lobatto(2 * n)[0]
    V_inv = lobatto(n)[3]
    value = C.chebvander(x_fine, n - 1) @ V_inv
    second = np.zeros((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        d2 = C.chebder(e, 2)
        second[:len(d2), j] = d2
    curvature = C.chebvander(x_fine, n - 1) @ second @ V_inv
    for a in (value, curvature):
        a.setflags(write=False)
    return value, curvature


@lru_cache(maxsize=64)
def derivative_matrix(n: int) -> np.ndarray:
    """Matrix mapping n Chebyshev coefficients to the n - 1 coefficients of the derivative."""
    D = np.zeros((n - 1, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        D[:, j] = C.chebder(e)
    D.setflags(write=False)
    return D
