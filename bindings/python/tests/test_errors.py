# SPDX-License-Identifier: MIT
"""ValueError, with the library's to_string text, for every invalid configuration the C++
tests cover (the default-constructed kNotConfigured cases do not exist in Python: every
constructor takes its configuration). Never a half-built object."""
import math

import numpy as np
import pytest

import arms_control as ac

INF, NAN = math.inf, math.nan


def limits(**kw):
    base = dict(angle_min=-1.5, angle_max=2.25, velocity_min=-3.0, velocity_max=2.0, acceleration_min=-50.0,
                acceleration_max=80.0, torque_max=5.0)
    base.update(kw)
    return ac.JointLimits(**base)


def settings(**kw):
    base = dict(period=0.0005, w1=1.0, w2=1.0, mode=ac.TrajectoryMode.Paper)
    base.update(kw)
    return ac.TrajectorySettings(**base)


E = ac.ConfigError
TRAJECTORY_CASES = [
    (limits(angle_min=NAN), settings(), E.NotANumber),
    (limits(torque_max=NAN), settings(), E.NotANumber),
    (limits(velocity_max=INF), settings(), E.InfiniteRate),
    (limits(acceleration_min=-INF), settings(), E.InfiniteRate),
    (limits(angle_min=2.25), settings(), E.AngleRangeEmpty),
    (limits(angle_min=INF), settings(), E.AngleRangeEmpty),
    (limits(velocity_min=0.0), settings(), E.VelocityMinNotNegative),
    (limits(velocity_max=-0.5), settings(), E.VelocityMaxNotPositive),
    (limits(acceleration_min=1.0), settings(), E.AccelerationMinNotNegative),
    (limits(acceleration_max=0.0), settings(), E.AccelerationMaxNotPositive),
    (limits(torque_max=0.0), settings(), E.TorqueMaxNotPositive),
    (limits(), settings(period=NAN), E.NotANumber),
    (limits(), settings(period=INF), E.InfiniteRate),
    (limits(), settings(w1=INF), E.InfiniteRate),
    (limits(), settings(period=0.0), E.SamplePeriodNotPositive),
    (limits(), settings(period=-1.0), E.SamplePeriodNotPositive),
    (limits(angle_min=-INF, angle_max=INF), settings(period=1e-160), E.SamplePeriodTooSmall),
    (limits(), settings(w2=0.0), E.WeightNotPositive),
    (limits(), settings(w1=1e-7), E.WeightOutOfRange),
    (limits(), settings(w2=1e7), E.WeightOutOfRange),
    (limits(velocity_max=1e6, acceleration_min=-1e-3), settings(period=1.0), E.BrakingHorizonTooLong),
    (limits(velocity_min=-1e-7, velocity_max=1e-7, acceleration_min=-1e-9, acceleration_max=1e-9),
     settings(period=1e-3), E.BelowResolution),
    (limits(), settings(mode=ac.TrajectoryMode(7)), E.UnknownMode),
    (limits(angle_max=1e200), settings(), E.MagnitudeTooLarge),
]


@pytest.mark.parametrize("lim,sets,error", TRAJECTORY_CASES, ids=[str(c[2]) for c in TRAJECTORY_CASES])
def test_trajectory_modifier_raises_value_error_with_the_library_text(lim, sets, error):
    assert sets.validate(lim) == error  # the case is the one named
    for cls in (ac.JointTrajectoryModifier,):
        with pytest.raises(ValueError) as info:
            cls(lim, sets, 0.0)
        assert error.text in str(info.value)


def test_float_modifier_rejects_what_only_float_cannot_resolve():
    lim = limits(acceleration_min=-1.0, acceleration_max=1.0)
    sets = settings(period=0.0005)
    ac.JointTrajectoryModifier(lim, sets)  # fine in double
    with pytest.raises(ValueError) as info:
        ac.JointTrajectoryModifierFloat(lim, sets)
    assert E.BelowResolution.text in str(info.value)


P = ac.PsmcConfigError
GOOD = dict(M=0.025, B=3.75, K=187.5, L=3125.0, J=0.0009, H=0.06, F=10.6)


def gains(**kw):
    g = dict(GOOD)
    g.update(kw)
    return ac.PsmcGains(**g)


PSMC_CASES = [
    (gains(M=NAN), 0.00025, P.NotANumber),
    (gains(F=NAN), 0.00025, P.NotANumber),
    (gains(), NAN, P.NotANumber),
    (gains(K=INF), 0.00025, P.InfiniteGain),
    (gains(H=-1.0), 0.00025, P.NegativeGain),
    (gains(F=0.0), 0.00025, P.TorqueLimitNotPositive),
    (gains(), 0.0, P.SamplePeriodNotPositive),
    (gains(), INF, P.SamplePeriodInfinite),
    (gains(M=0.0, B=0.0, K=0.0, L=0.0), 0.00025, P.PidCoefficientNotPositive),
    (gains(M=1e300), 1e-10, P.PidCoefficientInfinite),
    (gains(J=1e300), 1e-10, P.SwitchingCoefficientInvalid),
]


@pytest.mark.parametrize("g,period,error", PSMC_CASES, ids=[str(c[2]) for c in PSMC_CASES])
def test_psmc_raises_value_error_with_the_library_text(g, period, error):
    assert g.validate(period) == error
    with pytest.raises(ValueError) as info:
        ac.Psmc(g, period)
    assert error.text in str(info.value)


def test_joint_controller_raises_with_both_texts():
    spec = ac.joint("theta32")
    good = ac.JointControllerConfig(spec.limits, ac.TrajectorySettings(), spec.default_gains())
    ac.JointController(good, 0.0)
    cases = [
        (dict(decimation=0), ac.JointConfigError.DecimationInvalid, None),
        (dict(limits=limits(velocity_max=-1.0)), ac.JointConfigError.TrajectoryInvalid, E.VelocityMaxNotPositive),
        (dict(gains=gains(H=-1.0)), ac.JointConfigError.ControllerInvalid, P.NegativeGain),
        (dict(trajectory=settings(period=0.0)), ac.JointConfigError.TrajectoryInvalid, E.SamplePeriodNotPositive),
    ]
    for change, error, detail in cases:
        c = ac.JointControllerConfig(spec.limits, ac.TrajectorySettings(), spec.default_gains())
        for key, value in change.items():
            setattr(c, key, value)
        assert c.validate() == error
        with pytest.raises(ValueError) as info:
            ac.JointController(c, 0.0)
        assert error.text in str(info.value)
        if detail is not None:
            assert detail.text in str(info.value)


PLANT_CASES = [
    (dict(inertia=NAN), ac.PlantError.NotFinite),
    (dict(inertia=0.0), ac.PlantError.InertiaNotPositive),
    (dict(viscous=-1.0), ac.PlantError.NegativeParameter),
    (dict(dt=0.0), ac.PlantError.StepNotPositive),
    (dict(substeps=0), ac.PlantError.StepNotPositive),
    (dict(wall_stiffness=1e12), ac.PlantError.WallTooStiff),
]


@pytest.mark.parametrize("change,error", PLANT_CASES, ids=[str(c[1]) for c in PLANT_CASES])
def test_plant_raises_value_error(change, error):
    p = ac.JointPlantParams()
    for key, value in change.items():
        setattr(p, key, value)
    assert p.validate() == error
    with pytest.raises(ValueError) as info:
        ac.JointPlant(p)
    assert error.text in str(info.value)


def test_unknown_joint_and_texts():
    with pytest.raises(ValueError):
        ac.joint("theta99")
    assert ac.joint("wheel").name == "theta_w"
    assert ac.to_string(E.AngleRangeEmpty) == "angle_min must be less than angle_max"
    assert ac.to_string(ac.PsmcStatus.Ok) == "ok"
