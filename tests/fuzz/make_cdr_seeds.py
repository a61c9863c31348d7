#!/usr/bin/env python3
"""Writes the seed corpus of the cdr fuzz target (tests/fuzz/corpus/cdr/):
one sample of each IDL type (idl/*.idl) as cgda-world and cgda-host send
them, serialized by hand as Fast CDR 1.x does (encapsulation CDR_LE, plain
CDR: each primitive aligned to its size from the start of the data), behind
the target's first byte that picks the type. Usage: make_cdr_seeds.py DIR"""
import pathlib
import struct
import sys


class Cdr:
    def __init__(self):
        self.out = bytearray()

    def align(self, n):
        while len(self.out) % n:
            self.out.append(0)

    def put(self, fmt, v):
        size = struct.calcsize("<" + fmt)
        self.align(size)
        self.out += struct.pack("<" + fmt, v)
        return self

    def i32(self, v): return self.put("i", v)
    def u32(self, v): return self.put("I", v)
    def i64(self, v): return self.put("q", v)
    def u64(self, v): return self.put("Q", v)
    def f64(self, v): return self.put("d", v)

    def string(self, s):
        b = s.encode() + b"\0"
        self.u32(len(b))
        self.out += b
        return self

    def strings(self, ss):
        self.u32(len(ss))
        for s in ss:
            self.string(s)
        return self

    def doubles(self, vs):
        self.u32(len(vs))
        for v in vs:
            self.f64(v)
        return self

    def octets(self, bs):
        self.u32(len(bs))
        self.out += bytes(bs)
        return self

    def stamp(self):
        return self.i32(1765000000).u32(500000000)


ARM = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"]


def joint_state():
    return Cdr().stamp().string("rightArm").strings(ARM).doubles([0.1, -0.2, 0.3]).doubles([]).u64(7)


def joint_command():
    return Cdr().stamp().string("rightArm").u64(8).u32(3).strings(ARM).doubles([0.1, -0.2, 0.35]).f64(0.5)


def wrench():
    return Cdr().stamp().string("jr3").f64(1.5).f64(-0.25).f64(9.8).f64(0.01).f64(0).f64(-0.02)


def image():
    w, h = 4, 2
    return Cdr().stamp().string("camera").u32(w).u32(h).string("rgb8").octets(range(w * h * 3))


def feature_vector():
    return Cdr().stamp().strings(["painted_percent"]).doubles([37.5])


def execution_progress():
    c = Cdr().stamp().string("paint").string("oet").u32(3).i32(2).i32(13).i64(420).i64(140)
    return c.f64(1.25).f64(0.003).strings(["painted_percent"]).doubles([17.2]).doubles([-0.4])


def run_summary():
    c = Cdr().stamp().string("paint").string("oet").i64(1500).f64(2.0).f64(35.6).i32(13).i32(13)
    c.u32(1).string("painted_percent").f64(92.7).f64(96.6)
    return c.f64(0.003)


def action_model():
    return Cdr().stamp().string("paint").strings(["painted_percent"]).doubles([1.0]).i32(3).i32(1).doubles(
        [0.0, 48.5, 96.6])


# The order of the switch in cdr_fuzz.cc.
SAMPLES = [joint_state, joint_command, wrench, image, feature_vector, execution_progress, run_summary,
           action_model]

if __name__ == "__main__":
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    for k, make in enumerate(SAMPLES):
        payload = bytes([0x00, 0x01, 0x00, 0x00]) + bytes(make().out)  # CDR_LE
        (out / f"{k}-{make.__name__}.bin").write_bytes(bytes([k]) + payload)
