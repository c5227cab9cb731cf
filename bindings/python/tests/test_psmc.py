# SPDX-License-Identifier: MIT
"""Psmc against a numpy transcription of the discrete law in its textbook form
(backward differences at Tc of eq. (4), one saturation), |tau| <= F for any input,
run() == the step() loop bit for bit, tune_psmc against its formulas."""
import numpy as np
import pytest

import arms_control as ac
from conftest import SCALE


class TextbookPsmc:
    """eq. (4) discretised with backward differences at Tc, written from the paper's law:
    tau = M p'' - B alpha'' - K alpha' - L alpha, alpha' = theta - p, beta = p - r,
    tau = sat_F(tau*) where tau* is the torque that puts p on sigma = -J beta'' - H beta' - beta = 0."""

    def __init__(self, g, Tc, theta0):
        self.g, self.Tc = g, Tc
        self.p1 = self.p2 = theta0
        self.da1 = 0.0      # alpha'[k-1]
        self.alpha = 0.0    # alpha[k-1] = Tc sum of alpha'
        self.b1 = self.b2 = 0.0

    def step(self, theta, r):
        g, Tc = self.g, self.Tc
        G = g.M / Tc**2 + g.B / Tc + g.K + g.L * Tc
        # tau = G p - h with every term of eq. (4) that does not depend on p in h.
        h = (g.M * (2 * self.p1 - self.p2) / Tc**2 + g.B * (theta - self.da1) / Tc + g.K * theta
             + g.L * (self.alpha + Tc * theta))
        Q = g.J / Tc**2 + g.H / Tc + 1.0
        ps = r + (g.J * (2 * self.b1 - self.b2) / Tc**2 + g.H * self.b1 / Tc) / Q  # sigma(ps) = 0
        tau = float(np.clip(G * ps - h, -g.F, g.F))
        p = (tau + h) / G
        da = theta - p
        self.p2, self.p1 = self.p1, p
        self.da1 = da
        self.alpha += Tc * da
        self.b2, self.b1 = self.b1, p - r
        return tau, p


def test_psmc_equals_the_textbook_law(rng):
    Tc = 0.00025
    for _ in range(10 * SCALE):
        spec = ac.joints()[int(rng.integers(0, 12))]
        g = ac.tune_psmc(spec.inertia, float(rng.uniform(10, 150)), float(rng.uniform(0, 0.1)),
                         float(rng.uniform(0.2, 1.0)) * spec.limits.torque_max)
        n = 4000
        ref = np.repeat(rng.uniform(-1, 1, n // 400), 400) + 0.2 * np.sin(np.arange(n) * Tc * rng.uniform(1, 30))
        # The measured angle: a rigid joint driven by the torque (closed loop, in numpy).
        psmc = ac.Psmc(g, Tc, 0.0)
        oracle = TextbookPsmc(g, Tc, 0.0)
        theta, vel = 0.0, 0.0
        worst_tau, worst_p, saturated = 0.0, 0.0, 0
        for k in range(n):
            s = psmc.step(theta, ref[k])
            tau, p = oracle.step(theta, ref[k])
            # The module evaluates the same law relative to the previous proxy; rounding of the
            # textbook form is eps G |angle| in torque: tolerate 1e-9 G.
            G = g.M / Tc**2 + g.B / Tc + g.K + g.L * Tc
            worst_tau = max(worst_tau, abs(s.tau - tau) / (1e-9 * G))
            worst_p = max(worst_p, abs(s.proxy - p))
            assert abs(s.tau) <= g.F
            saturated += s.saturated
            vel += Tc * s.tau / (1.2 * spec.inertia)
            theta += Tc * vel
        assert worst_tau <= 1.0 and worst_p <= 1e-9, (worst_tau, worst_p)
        assert saturated > 0  # the steps saturate: the sat branch is compared too


def test_torque_bounded_and_finite_for_any_input(rng):
    g = ac.joint("theta32").default_gains()
    psmc = ac.Psmc(g, 0.00025, 0.0)
    n = 5000 * SCALE
    bad = np.array([np.nan, np.inf, -np.inf, 1e300, -1e300, 1e20])
    theta = np.where(rng.random(n) < 0.1, rng.choice(bad, n), rng.normal(0, 2, n))
    ref = np.where(rng.random(n) < 0.1, rng.choice(bad, n), rng.normal(0, 2, n))
    out = psmc.run(theta, ref)
    assert np.all(np.isfinite(out["tau"])) and np.all(np.abs(out["tau"]) <= g.F)


def test_run_equals_the_step_loop_bit_for_bit(rng):
    g = ac.joint("theta22").default_gains()
    n = 3000
    theta = np.cumsum(rng.normal(0, 0.01, n))
    theta[rng.integers(0, n, 20)] = np.nan
    ref = np.repeat(rng.uniform(-1, 1, n // 300), 300)
    a, b = ac.Psmc(g, 0.00025, 0.0), ac.Psmc(g, 0.00025, 0.0)
    out = a.run(theta, ref)
    samples = [b.step(float(x), float(r)) for x, r in zip(theta, ref)]
    assert np.array_equal(out["tau"], [s.tau for s in samples])
    assert np.array_equal(out["proxy"], [s.proxy for s in samples])
    assert np.array_equal(out["sigma"], [s.sigma for s in samples])
    assert np.array_equal(out["saturated"], [s.saturated for s in samples])
    assert np.array_equal(out["status"], [int(s.status) for s in samples])


def test_tune_psmc_formulas():
    M, w, H, F = 0.025, 50.0, 0.0, 10.6
    g = ac.tune_psmc(M, w, H, F)
    assert (g.M, g.B, g.K, g.L) == (M, 3 * M * w, 3 * M * w * w, M * w * w * w)
    assert g.H == 3 / w and g.J == (3 / w) ** 2 / 4 and g.F == F


def test_run_rejects_mismatched_lengths():
    psmc = ac.Psmc(ac.joint("theta32").default_gains())
    with pytest.raises(ValueError):
        psmc.run(np.zeros(3), np.zeros(4))


def test_float_psmc_matches_double_to_float_rounding(rng):
    g = ac.joint("theta32").default_gains()
    n = 2000
    theta = np.cumsum(rng.normal(0, 0.002, n))
    ref = np.repeat(rng.uniform(-0.5, 0.5, n // 200), 200)
    d = ac.Psmc(g, 0.00025, 0.0).run(theta, ref)
    f = ac.PsmcFloat(g, 0.00025, 0.0).run(theta.astype(np.float32), ref.astype(np.float32))
    assert f["tau"].dtype == np.float32
    assert np.all(np.abs(f["tau"]) <= np.float32(g.F))
    # Float rounding of the angles (1e-7 rad) times G (~4e5 Nm/rad) bounds the torque difference.
    G = g.pid_coefficient(0.00025)
    assert np.max(np.abs(f["tau"] - d["tau"])) <= 1e-6 * G
