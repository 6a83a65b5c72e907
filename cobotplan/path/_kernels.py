"""Compiled B-spline kernels (The NURBS Book, A2.1 and A2.3).

`order` is the B-spline order k (degree k - 1). Knots are clamped: the first and
last k knots repeat. Every function here is pure and allocation-light, because
the optimiser calls them hundreds of thousands of times per move.
"""
import math

import numpy as np

from cobotplan._jit import njit


@njit(cache=True)
def find_span(knots, order, n_ctrl, u):
    """Index i with knots[i] <= u < knots[i+1], clamped to the last span at u = end."""
    p = order - 1
    if u >= knots[n_ctrl]:
        return n_ctrl - 1
    if u <= knots[p]:
        return p
    lo, hi = p, n_ctrl
    mid = (lo + hi) // 2
    while u < knots[mid] or u >= knots[mid + 1]:
        if u < knots[mid]:
            hi = mid
        else:
            lo = mid
        mid = (lo + hi) // 2
    return mid


@njit(cache=True)
def workspace(order):
    """Scratch memory for basis_ders_ws, so that hot loops do not allocate."""
    return np.empty((order + 4, order))


@njit(cache=True)
def basis_ders(knots, order, span, u, n_der, out):
    """Non-zero basis functions and their derivatives up to n_der, into out[n_der+1, order]."""
    return basis_ders_ws(knots, order, span, u, n_der, out, workspace(order))


@njit(cache=True)
def basis_ders_ws(knots, order, span, u, n_der, out, ws):
    p = order - 1
    ndu = ws[:order]
    left = ws[order]
    right = ws[order + 1]
    ndu[0, 0] = 1.0
    for j in range(1, order):
        left[j] = u - knots[span + 1 - j]
        right[j] = knots[span + j] - u
        saved = 0.0
        for r in range(j):
            ndu[j, r] = right[r + 1] + left[j - r]
            temp = ndu[r, j - 1] / ndu[j, r]
            ndu[r, j] = saved + right[r + 1] * temp
            saved = left[j - r] * temp
        ndu[j, j] = saved
    for j in range(order):
        out[0, j] = ndu[j, p]
    for k in range(1, n_der + 1):
        for j in range(order):
            out[k, j] = 0.0
    a = ws[order + 2 : order + 4]
    for r in range(order):
        s1, s2 = 0, 1
        a[0, 0] = 1.0
        for k in range(1, min(n_der, p) + 1):
            d = 0.0
            rk = r - k
            pk = p - k
            if r >= k:
                a[s2, 0] = a[s1, 0] / ndu[pk + 1, rk]
                d = a[s2, 0] * ndu[rk, pk]
            j1 = 1 if rk >= -1 else -rk
            j2 = k - 1 if r - 1 <= pk else p - r
            for j in range(j1, j2 + 1):
                a[s2, j] = (a[s1, j] - a[s1, j - 1]) / ndu[pk + 1, rk + j]
                d += a[s2, j] * ndu[rk + j, pk]
            if r <= pk:
                a[s2, k] = -a[s1, k - 1] / ndu[pk + 1, r]
                d += a[s2, k] * ndu[r, pk]
            out[k, r] = d
            s1, s2 = s2, s1
    fac = float(p)
    for k in range(1, n_der + 1):
        for j in range(order):
            out[k, j] *= fac
        fac *= p - k
    return out


@njit(cache=True)
def eval_ders_ws(knots, order, ctrl, u, n_der, out, b, ws):
    n_ctrl = ctrl.shape[0]
    span = find_span(knots, order, n_ctrl, u)
    basis_ders_ws(knots, order, span, u, n_der, b, ws)
    dim = ctrl.shape[1]
    for k in range(n_der + 1):
        for d in range(dim):
            acc = 0.0
            for j in range(order):
                acc += b[k, j] * ctrl[span - order + 1 + j, d]
            out[k, d] = acc
    return out


@njit(cache=True)
def grid_basis(knots, order, n_ctrl, u_grid, n_der):
    """Spans and basis derivatives at fixed parameters: computed once per knot vector."""
    m = u_grid.shape[0]
    spans = np.empty(m, dtype=np.int64)
    basis = np.empty((m, n_der + 1, order))
    for i in range(m):
        spans[i] = find_span(knots, order, n_ctrl, u_grid[i])
        basis_ders(knots, order, spans[i], u_grid[i], n_der, basis[i])
    return spans, basis


@njit(cache=True)
def eval_grid(ctrl, spans, basis, out):
    """C and derivatives at precomputed grid parameters into out[m, n_der+1, dim]."""
    m, n_d, order = basis.shape
    dim = ctrl.shape[1]
    if dim == 3:  # the hot case: three accumulators let the compiler keep them in registers
        for i in range(m):
            first = spans[i] - order + 1
            for k in range(n_d):
                ax = ay = az = 0.0
                for j in range(order):
                    b = basis[i, k, j]
                    ax += b * ctrl[first + j, 0]
                    ay += b * ctrl[first + j, 1]
                    az += b * ctrl[first + j, 2]
                out[i, k, 0] = ax
                out[i, k, 1] = ay
                out[i, k, 2] = az
        return out
    for i in range(m):
        first = spans[i] - order + 1
        for k in range(n_d):
            for d in range(dim):
                acc = 0.0
                for j in range(order):
                    acc += basis[i, k, j] * ctrl[first + j, d]
                out[i, k, d] = acc
    return out


def clamped_uniform_knots(n_ctrl: int, order: int) -> np.ndarray:
    """Clamped knot vector with uniform interior knots on [0, 1]."""
    n_inner = n_ctrl - order
    inner = np.linspace(0.0, 1.0, n_inner + 2)[1:-1]
    return np.concatenate([np.zeros(order), inner, np.ones(order)])


@njit(cache=True)
def eval_many(knots, order, ctrl, u, n_der):
    """The n_der-th derivative at every parameter in u, shape (len(u), dim)."""
    out = np.empty((u.shape[0], ctrl.shape[1]))
    buf = np.empty((n_der + 1, ctrl.shape[1]))
    b = np.empty((n_der + 1, order))
    ws = workspace(order)
    for i in range(u.shape[0]):
        eval_ders_ws(knots, order, ctrl, min(max(u[i], 0.0), 1.0), n_der, buf, b, ws)
        out[i] = buf[n_der]
    return out


@njit(cache=True)
def arc_length(knots, order, ctrl, u0, u1, nodes, weights, buf, b, ws):
    """Arc length from u0 to u1 (u0 <= u1) by one Gauss rule (nodes, weights on [0, 1]) per knot span
    crossed: |C'| is smooth only within a span, and one rule across a knot errs by ~1e-10 m on a 1 mm
    step, which a controller sees as a jerk spike at a 1 ms period. buf, b, ws: scratch of eval_ders_ws
    with at least two rows."""
    n_ctrl = ctrl.shape[0]
    total = 0.0
    a = u0
    while a < u1:
        edge = knots[find_span(knots, order, n_ctrl, a) + 1]
        end = min(u1, edge) if edge > a else u1
        h = end - a
        acc = 0.0
        for g in range(nodes.shape[0]):
            eval_ders_ws(knots, order, ctrl, a + h * nodes[g], 1, buf, b, ws)
            acc += weights[g] * math.sqrt(buf[1, 0] ** 2 + buf[1, 1] ** 2 + buf[1, 2] ** 2)
        total += acc * h
        a = end
    return total
