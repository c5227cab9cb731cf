# SPDX-License-Identifier: MIT
"""solve_rate_qp against a brute-force enumeration of active sets in numpy.

The QP (eq. (2)) in the e-variables: minimise e^T P e with P from the weights, subject to 12
rows a_i^T e <= b_i. The Hessian is 3x3 positive definite, so the optimum is the minimiser of
the objective on the equality set of some set of at most 3 of its active rows (linearly
independent rows suffice). The oracle solves the KKT system of every such subset (299 of
them), keeps the primal-feasible solutions and takes the one with the least objective.
"""
import itertools

import numpy as np

import arms_control as ac
from conftest import SCALE


def rows(c, r1, r2, vl, vh, al, ah):
    """A e <= b for the 12 rows, in the order 4 h + RowKind."""
    A, b = [], []
    # phi_h = c_h + e_h; phi_{-1} = r1, phi_{-2} = r2 (constants).
    def phi(h):  # (coefficient vector on e, constant)
        v = np.zeros(3)
        if h >= 0:
            v[h] = 1.0
            return v, c[h]
        return v, (r1 if h == -1 else r2)
    for h in range(3):
        (v0, k0), (v1, k1), (v2, k2) = phi(h), phi(h - 1), phi(h - 2)
        dv, dk = v0 - v1, k0 - k1                       # phi_h - phi_{h-1}
        av, ak = v0 - 2 * v1 + v2, k0 - 2 * k1 + k2     # phi_h - 2 phi_{h-1} + phi_{h-2}
        A += [-dv, dv, -av, av]
        b += [dk - vl, vh - dk, ak - al, ah - ak]
    return np.array(A), np.array(b)


def brute_force(c, r1, r2, w, vl, vh, al, ah):
    P = np.array([[w[0] + w[1], -w[1], 0.0], [-w[1], w[1] + w[2], -w[2]], [0.0, -w[2], w[2]]])
    A, b = rows(c, r1, r2, vl, vh, al, ah)
    scale = max(1.0, np.abs(c).max(), abs(r1), abs(r2))
    tol = 1e-10 * scale
    best, best_cost = None, np.inf
    for k in range(4):
        for subset in itertools.combinations(range(12), k):
            S = list(subset)
            K = np.zeros((3 + k, 3 + k))
            K[:3, :3] = 2 * P
            rhs = np.zeros(3 + k)
            if k:
                K[:3, 3:] = A[S].T
                K[3:, :3] = A[S]
                rhs[3:] = b[S]
            try:
                sol = np.linalg.solve(K, rhs)
            except np.linalg.LinAlgError:
                continue
            e = sol[:3]
            if np.all(A @ e <= b + tol):
                cost = e @ P @ e
                if cost < best_cost - 1e-15 * scale**2:
                    best, best_cost = e, cost
    return c + best, best_cost


def test_qp_equals_brute_force(rng):
    T = 0.0005
    checked_modified = 0
    for _ in range(60 * SCALE):
        vmax, amax = rng.uniform(1, 20), rng.uniform(20, 2000)
        vl, vh = -T * vmax * rng.uniform(0.5, 1.5), T * vmax
        al, ah = -T * T * amax * rng.uniform(0.5, 1.5), T * T * amax
        r1 = rng.uniform(-2, 2)
        p = rng.uniform(0.9 * vl, 0.9 * vh)  # a valid state: the previous step inside the velocity bounds
        r2 = r1 - p
        c = r1 + np.cumsum(rng.normal(0, 1, 3) * rng.choice([T * T * amax, T * vmax, 0.1]))
        w = (1.0, float(rng.uniform(0.1, 10)), float(rng.uniform(0.1, 10)))
        sol = ac.solve_rate_qp(c, r1, r2, vl, vh, al, ah, weight=w)
        expected, _ = brute_force(c, r1, r2, w, vl, vh, al, ah)
        scale = max(1.0, np.abs(c).max())
        assert np.allclose(sol.phi, expected, rtol=0, atol=1e-12 * scale * 1e2), (sol.phi, expected)
        if sol.status == ac.RateQpStatus.Unmodified:
            assert list(sol.phi) == list(c)  # bit for bit
        else:
            checked_modified += 1
            # Every reported active row holds with equality (to rounding).
            A, b = rows(c, r1, r2, vl, vh, al, ah)
            e = np.array(sol.phi) - c
            for i in range(12):
                if sol.active_rows >> i & 1:
                    assert abs(A[i] @ e - b[i]) <= 1e-9 * scale
    assert checked_modified > 20  # the instances exercise the constrained case


def test_qp_rejects_bad_bounds():
    import pytest
    with pytest.raises(ValueError):
        ac.solve_rate_qp([0, 0, 0], 0, 0, 0.01, 0.01, -1, 1)
    with pytest.raises(ValueError):
        ac.solve_rate_qp([0, np.nan, 0], 0, 0, -0.01, 0.01, -1, 1)
    with pytest.raises(ValueError):
        ac.solve_rate_qp([0, 0, 0], 0, 0, -0.01, 0.01, -1, 1, weight=(1, 0, 1))
    # A subnormal weight (its reciprocal, which the solver multiplies by, is infinite) and one beyond the range.
    with pytest.raises(ValueError):
        ac.solve_rate_qp([0, 0, 0], 0, 0, -0.01, 0.01, -1, 1, weight=(1, 1e-320, 1))
    with pytest.raises(ValueError):
        ac.solve_rate_qp([0, 0, 0], 0, 0, -0.01, 0.01, -1, 1, weight=(1, 1, 1e7))
