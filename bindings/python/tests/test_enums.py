# SPDX-License-Identifier: MIT
"""Every enum of the module against the C++ headers, read by a small parser here (not from the
module): the same enumerators (C++ name without the leading k, None_ for kNone) with the same
integer values, `.text` and to_string() equal to the header's to_string text, and the type
stubs listing the same members. Then the scenario and robot errors as ValueError, each with
the library's text and the enum value's name."""
import math
import os
import re

import numpy as np
import pytest

import arms_control as ac

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..")
STUBS = os.path.join(os.path.dirname(__file__), "..", "arms_control.pyi")

# Python name -> (C++ name, header under include/arms/, whether it has a to_string).
ENUMS = {
    "ConfigError": ("ConfigError", "trajectory/joint_limits.hpp", True),
    "TrajectoryMode": ("TrajectoryMode", "trajectory/joint_limits.hpp", True),
    "TrajectoryStatus": ("TrajectoryStatus", "trajectory/joint_trajectory_modifier.hpp", True),
    "TargetKind": ("TargetKind", "trajectory/target_lookahead.hpp", True),
    "RateQpStatus": ("RateQpStatus", "qp/rate_qp.hpp", True),
    "RowKind": ("RowKind", "qp/rate_qp.hpp", True),
    "PsmcConfigError": ("PsmcConfigError", "control/psmc.hpp", True),
    "PsmcStatus": ("PsmcStatus", "control/psmc.hpp", True),
    "JointConfigError": ("JointConfigError", "control/joint_config.hpp", True),
    "ReferenceHold": ("ReferenceHold", "control/reference_hold.hpp", True),
    "PlantError": ("PlantError", "sim/joint_plant.hpp", True),
    "WallSide": ("WallSide", "sim/joint_plant.hpp", False),
    "IkStatus": ("IkStatus", "kinematics/ik_status.hpp", True),
    "RobotConfigError": ("RobotConfigError", "robot/robot_parameters.hpp", True),
    "ParseStatus": ("ParseStatus", "motion/scenario_csv.hpp", True),
    "KeyframeError": ("KeyframeError", "motion/scenario.hpp", True),
}

LITERAL = r'"(?:[^"\\]|\\.)*"'


def header_enum(cpp_name, header, has_text):
    """[(python name, value, text or None)] as the header declares them."""
    with open(os.path.join(ROOT, "include", "arms", header)) as f:
        src = f.read()
    body = re.search(r"enum class %s\s*:\s*[\w:]+\s*\{(.*?)\};" % cpp_name, src, re.S)
    assert body, f"enum class {cpp_name} not found in {header}"
    code = re.sub(r"//[^\n]*", "", body.group(1))
    out, value = [], 0
    for item in filter(None, (s.strip() for s in code.split(","))):
        m = re.fullmatch(r"k(\w+)(?:\s*=\s*(\d+))?", item)
        assert m, f"{cpp_name}: cannot read enumerator {item!r}"
        if m.group(2) is not None:
            value = int(m.group(2))
        out.append([m.group(1), value, None])
        value += 1
    if has_text:
        texts = {}
        for name, literals in re.findall(r"case %s::k(\w+):\s*return\s+((?:%s\s*)+);" % (cpp_name, LITERAL), src):
            texts[name] = "".join(s[1:-1] for s in re.findall(LITERAL, literals))
        for row in out:
            assert row[0] in texts, f"{cpp_name}::k{row[0]} has no to_string case"
            assert "\\" not in texts[row[0]], "an escape sequence: extend the parser"
            row[2] = texts[row[0]]
    return [("None_" if n == "None" else n, v, t) for n, v, t in out]


def stub_members(py_name):
    with open(STUBS) as f:
        src = f.read()
    body = re.search(r"^class %s\([\w.]+\):\n((?:    \w+ = \d+(?:  #[^\n]*)?\n)+)" % py_name, src, re.M)
    assert body, f"{py_name} missing from the stubs"
    return [(n, int(v)) for n, v in re.findall(r"^    (\w+) = (\d+)", body.group(1), re.M)]


@pytest.mark.parametrize("py_name", sorted(ENUMS))
def test_enum_matches_the_header_and_the_stubs(py_name):
    expected = header_enum(*ENUMS[py_name])
    assert expected, py_name
    cls = getattr(ac, py_name)
    assert sorted(cls.__members__) == sorted(n for n, _, _ in expected)
    for name, value, text in expected:
        member = getattr(cls, name)
        assert int(member) == value
        assert str(member) == f"{py_name}.{name}"
        if text is not None:
            assert member.text == text
            assert ac.to_string(member) == text
    assert stub_members(py_name) == [(n, v) for n, v, _ in expected]


def test_the_new_wheel_frame_error_is_there():
    assert ac.RobotConfigError.WheelFrameInvalid.text.startswith("wheel_frame must be 0 (off) or a power of two")


HEADER = ",".join(["t", "a1x", "a1y", "a1z", "a1h", "a2x", "a2y", "a2z", "a3x", "a3y", "a3z", "a4x", "a4y", "a4z",
                   "wheel_rate"])


def row(t, *values):
    v = list(values) + [0.0] * (14 - len(values))
    return ",".join(repr(float(x)) for x in [t] + v)


S = ac.ParseStatus
PARSE_CASES = [  # (text, status, "line L[, field F]")
    ("", S.MissingHeader, "line 1"),  # the end of the input: the line after the last one
    ("# only a comment\n", S.MissingHeader, "line 2"),
    (row(0.0) + "\n", S.MissingHeader, "line 1"),
    (HEADER.replace("a1y", "b1y") + "\n" + row(0.0) + "\n", S.UnknownColumn, "line 1, field a1y"),
    (HEADER.replace("a1y", "a1x") + "\n" + row(0.0) + "\n", S.BadHeader, "line 1, field a1y"),
    (HEADER.replace(",wheel_rate", "") + "\n", S.BadHeader, "line 1, field wheel_rate"),
    (HEADER + "\n" + row(0.0) + ",0\n", S.FieldCount, "line 2, field 16"),
    (HEADER + "\n0,0,0\n", S.FieldCount, "line 2, field a1z"),
    (HEADER + "\n0,x" + ",0" * 13 + "\n", S.NotNumeric, "line 2, field a1x"),
    (HEADER + "\n," + ",0" * 13 + "\n", S.NotNumeric, "line 2, field t"),
    (HEADER + "\n0,0,nan" + ",0" * 12 + "\n", S.NotFinite, "line 2, field a1y"),
    (HEADER + "\n0,0,0,1e999" + ",0" * 11 + "\n", S.NotFinite, "line 2, field a1z"),
    (HEADER + "\n" + row(1.0) + "\n" + row(1.0) + "\n", S.TimeNotIncreasing, "line 3, field t"),
    (HEADER + "\n", S.NoKeyframes, "line 2"),
    (HEADER + "\n" + row(0.0, 1e200) + "\n", S.OutOfRange, "line 2, field a1x"),
    (HEADER + "\n" + row(0.0) + "\n" + row(1e-160, 0.0, 1.0) + "\n", S.SlopeTooLarge, "line 3, field a1y"),
]


@pytest.mark.parametrize("text,status,where", PARSE_CASES, ids=[f"{c[1].name}-{i}" for i, c in enumerate(PARSE_CASES)])
def test_read_scenario_names_the_status(text, status, where):
    with pytest.raises(ValueError) as info:
        ac.read_scenario(text)
    message = str(info.value)
    assert message == f"invalid scenario: {where}: {status.text} (ParseStatus.{status.name})"


def test_every_parse_error_has_a_case():
    covered = {c[1] for c in PARSE_CASES} | {S.StreamError}
    assert covered == set(S.__members__.values()) - {S.Ok}


def test_read_scenario_file_of_a_directory_is_a_stream_error(tmp_path):
    with pytest.raises(ValueError) as info:
        ac.read_scenario_file(str(tmp_path))
    assert str(info.value).endswith(f": {S.StreamError.text} (ParseStatus.StreamError)")


K = ac.KeyframeError
KEYFRAME_CASES = [  # (keyframe 1 after keyframe 0 at t = 0, all zero; error; field)
    ([1.0, math.nan] + [0.0] * 13, K.NotFinite, "a1x"),
    ([1.0] + [0.0] * 13 + [math.inf], K.NotFinite, "wheel_rate"),
    ([math.nan] + [0.0] * 14, K.NotFinite, "t"),
    ([0.0] * 15, K.TimeNotIncreasing, "t"),
    ([-1.0] + [0.0] * 14, K.TimeNotIncreasing, "t"),
    ([1e151] + [0.0] * 14, K.OutOfRange, "t"),
    ([1.0, 0.0, 0.0, -1e151] + [0.0] * 11, K.OutOfRange, "a1z"),
    ([1e-160, 0.0, 0.0, 0.0, 1.0] + [0.0] * 10, K.SlopeTooLarge, "a1h"),
]


@pytest.mark.parametrize("second,error,field", KEYFRAME_CASES, ids=[f"{c[1].name}-{i}" for i, c in enumerate(KEYFRAME_CASES)])
def test_scenario_from_array_names_the_keyframe_error(second, error, field):
    keyframes = np.array([[0.0] * 15, second])
    with pytest.raises(ValueError) as info:
        ac.Scenario.from_array(keyframes)
    assert str(info.value) == f"invalid scenario: keyframe 1, field {field}: {error.text} (KeyframeError.{error.name})"
    assert {c[1] for c in KEYFRAME_CASES} == set(K.__members__.values()) - {K.None_}


@pytest.mark.parametrize("motor", range(12))
def test_robot_controller_names_the_motor_and_the_error(motor):
    for bad in (math.nan, math.inf, -math.inf):
        start = np.zeros(12)
        start[motor] = bad
        other = (motor + 5) % 12
        start[other] = math.nan  # the first non-finite motor is the one named
        first = min(motor, other)
        with pytest.raises(ValueError) as info:
            ac.RobotController(start)
        e = ac.RobotConfigError.StartNotFinite
        assert str(info.value) == f"invalid robot configuration (motor {first}): {e.text} (RobotConfigError.StartNotFinite)"
