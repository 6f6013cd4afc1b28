"""Small dense linear algebra for the compiled kernels (numba; no LAPACK, which is slow to compile)."""

import numpy as np
from numba import njit

__all__ = ["solve_in_place", "least_squares_small"]


@njit(cache=True, error_model="numpy")
def solve_in_place(A, b, n):
    """Solve A x = b by Gaussian elimination with partial pivoting; x overwrites b.
    Returns False if A is singular to working precision (A is destroyed)."""
    scale = 0.0
    for i in range(n):
        for j in range(n):
            scale = max(scale, abs(A[i, j]))
    if scale == 0.0:
        return False
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if abs(A[p, c]) <= 1e-13 * scale:
            return False
        if p != c:
            for j in range(n):
                A[c, j], A[p, j] = A[p, j], A[c, j]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            m = A[r, c] / A[c, c]
            for j in range(c, n):
                A[r, j] -= m * A[c, j]
            b[r] -= m * b[c]
    for c in range(n - 1, -1, -1):
        acc = b[c]
        for j in range(c + 1, n):
            acc -= A[c, j] * b[j]
        b[c] = acc / A[c, c]
    return True


@njit(cache=True, error_model="numpy")
def least_squares_small(M, b):
    """The least-squares solution of ``M z = b`` (M of m × n, m ≥ n; small): the normal equations
    ``(MᵀM + εI) z = Mᵀb`` with ε = 1e-14·trace(MᵀM), which is the exact solution when one exists
    and M has full column rank, and tends to the least-norm one when M is rank deficient."""
    m, n = M.shape
    A = np.zeros((n, n))
    r = np.zeros(n)
    for i in range(n):
        for k in range(n):
            acc = 0.0
            for q in range(m):
                acc += M[q, i] * M[q, k]
            A[i, k] = acc
        acc = 0.0
        for q in range(m):
            acc += M[q, i] * b[q]
        r[i] = acc
    tr = 0.0
    for i in range(n):
        tr += A[i, i]
    for i in range(n):
        A[i, i] += 1e-14 * tr
    if not solve_in_place(A, r, n):
        r[:] = 0.0
    return r
