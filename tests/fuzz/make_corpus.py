#!/usr/bin/env python3
"""Writes the seed corpus of every fuzz target: tests/fuzz/corpus/<target>/seed_NNN, and the
hand-made regression inputs of the bad-input classes fixed so far: tests/fuzz/regression/<target>/case_*.
(Crash inputs found by scripts/fuzz.sh are copied into tests/fuzz/regression/<target>/ by hand;
this script never deletes them.)

Deterministic (seeded): running it again gives the same files. Usage:
    /usr/bin/python3 tests/fuzz/make_corpus.py [output directory, default: tests/fuzz/corpus]
The binary targets get short random byte strings with a few hand-chosen leading bytes (which
select the scalar type, the kind of limits, the arm, ...); the text targets get small valid and
broken CSV texts. Keep the files tiny: libFuzzer grows them itself.
"""
import math
import os
import random
import shutil
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "corpus")


def write(target, files):
    directory = os.path.join(OUT, target)
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(directory)
    for i, data in enumerate(files):
        with open(os.path.join(directory, "seed_%03d" % i), "wb") as f:
            f.write(data)


def binary(rng, count, lead_choices, lengths=(8, 160)):
    files = []
    for i in range(count):
        lead = bytes(rng.choice(choices) for choices in lead_choices)
        body = bytes(rng.randrange(256) for _ in range(rng.randrange(*lengths)))
        files.append(lead + body)
    return files


def doubles(*values):
    return b"".join(struct.pack("<d", v) for v in values)


def main():
    rng = random.Random(20261218)
    every = range(256)
    # trajectory: [type][kind: limits kind, preset T, symmetric rates][...]
    traj = binary(rng, 32, [every, every])
    traj += [bytes([0, 0x20 | k]) + bytes(40) for k in range(4)]  # ARMS T, each kind of limits, zeros
    traj += [bytes([1, 0x20 | 0x40 | 0x80 | k, 0, 0, 7]) + bytes([0]) + doubles(1e300) for k in range(4)]
    write("trajectory", traj)
    write("psmc", binary(rng, 32, [every, [1, 3, 5, 7, 0, 2]]))
    write("arm_ik", binary(rng, 40, [every, every]))
    write("whole_body", binary(rng, 24, [every, [0, 1, 2, 3]], lengths=(8, 60)))
    write("robot_controller", binary(rng, 24, [every, [0, 1]], lengths=(8, 400)))
    header = "t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate\n"
    texts = [header + "0," + ",".join("0" for _ in range(14)) + "\n"]
    for n in range(20):
        rows = []
        t = 0.0
        for _ in range(rng.randrange(1, 5)):
            t += rng.choice([0.5, 1.0, 1e-3, 2.0])
            rows.append("%g," % t + ",".join("%.3g" % rng.uniform(-0.4, 0.4) for _ in range(14)))
        text = "# seed %d\n" % n + header + "\n".join(rows) + "\n"
        if n % 4 == 3:  # broken on purpose: a field, a column, a time
            text = text.replace(",", ",x", 1) if n % 8 == 3 else text.replace("\n", ",1\n", 2)
        texts.append(text)
    texts += ["", "\xef\xbb\xbf" + header, header + "1e400," + "0," * 13 + "0\n", "t\n0\n"]
    write("scenario", [t.encode("latin-1") for t in texts])
    csvs = ["cmd\n0\n1e308\n0\n", "t,cmd\n0,1,5\n", "a,b\r\n1.5, -2\r\n", " nan , inf ,-inf\n", "+1,+-1,1e400,1e-400\n",
            "0x1p-2,1.5x,,\n", "\n\n\n", "1,2,3"]
    for _ in range(16):
        csvs.append("\n".join(",".join(rng.choice(["1", "-0", "2.5e-3", "nan", "inf", "x", "", " 7 "])
                                       for _ in range(rng.randrange(1, 5))) for _ in range(rng.randrange(1, 6))))
    write("csv", [bytes([rng.randrange(256)]) + c.encode() for c in csvs])


def u16(x):
    return struct.pack(">H", max(0, min(65535, int(round(x * 65535)))))


def regression():
    """Inputs that encode the reported failures, in the harnesses' formats (fuzz_*.cpp)."""
    directory = os.path.join(HERE, "regression")

    def put(target, name, data):
        os.makedirs(os.path.join(directory, target), exist_ok=True)
        with open(os.path.join(directory, target, "case_" + name), "wb") as f:
            f.write(data)

    def raw(v):  # Input::any(): tag 0 = a raw bit pattern (little-endian)
        return bytes([0]) + struct.pack("<d", v)

    # fuzz_trajectory, double: an unlimited joint like the wheel (T = 0.5 ms, symmetric rates,
    # |a| = 200, vmax = 15), then a stream of raw commands, held after the input ends.
    def wheel(mode_bits, commands):
        head = bytes([0, 0x20 | 0x40 | 0x80 | 3]) + u16(math.log10(200) / 3.5) + u16((math.log10(150) + 3) / 9)
        head += u16(0.5) + u16(0.5) + bytes([0x03 | mode_bits]) + u16(0.5)
        return head + b"".join(bytes([0]) + raw(c) for c in commands)

    put("trajectory", "unlimited_huge_paper", wheel(0, [0, -1e308, 1e308, -1e308, 0]))
    put("trajectory", "unlimited_huge_no_overshoot", wheel(4, [0, 1e308, 0, 0]))
    # the same joint with limits about [-1, 1] (kind 0: centre, width), a command far beyond held
    def limited(mode_bits, command, type_byte=0):
        head = bytes([type_byte, 0x20 | 0x40 | 0x80 | 0]) + u16(math.log10(200) / 3.5) + u16((math.log10(150) + 3) / 9)
        head += u16(0.5) + u16((2 - 0.01) / (6 - 0.01)) + bytes([0x03 | mode_bits]) + u16(0.5)
        return head + bytes([0]) + raw(command)

    put("trajectory", "far_command_no_overshoot_double", limited(4, 5.6e10))
    put("trajectory", "near_limit_command_paper", limited(0, 1.0 + 3e-2))
    # fuzz_arm_ik, double, Arm 2: the target (0.05, -1e200, 0)
    ik = bytes([0, 0x00]) + u16(0.5) * 3
    ik += bytes([4]) + u16((0.05 / 0.3 + 2) / 4)  # typical 0.3 times uniform(-2, 2)
    ik += raw(-1e200) + bytes([1, 3])            # -1e200, then 0
    put("arm_ik", "leg_target_1e200", ik)


if __name__ == "__main__":
    main()
    regression()
