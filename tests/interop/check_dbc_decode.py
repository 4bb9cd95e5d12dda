#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""DBC decode test: configs/can/torsion.dbc describes docs/can-wire-format.md.

torsion-canplay writes candump -L logs (classic and FD; ticks, ias_i16, ias_f32) and, for the
same seed, the encoder edges it sent as a counter-card recording (docs/counter-card-format.md).
python3-can reads the logs, python3-canmatrix decodes every frame with the DBC, and:
  - ticks: the counts rebuilt from the DBC signals (n_1, then n_j = n_(j-1) + delta_j for j <= k)
    and the sequence numbers equal the recording, edge for edge, classic and FD;
  - IAS: i16 and f32 streams of the same simulation agree to the i16 quantisation, and the
    sample indices advance by k from frame to frame.
canmatrix insists on the DBC length, so shorter frames are zero-padded to it first (what a DBC
cannot say: docs/can-wire-format.md, "DBC"). Exit 0 on success, 1 on a failed check.
"""
import argparse
import logging
import os
import struct
import subprocess
import sys

import can

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # "xlsx is not supported" and the like
import canmatrix.formats  # noqa: E402

SECONDS = "0.4"
SEED = "11"


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def canplay(exe, work, name, *args):
    path = os.path.join(work, name)
    dest = ["--record", path] if name.endswith(".tcnt") else ["--log", path]
    subprocess.run([exe, *dest, "--seconds", SECONDS, "--seed", SEED, "--fault", "inner", "--rate", "max",
                    *args], check=True)
    return path


def recorded_ticks(path):
    """(sequence, ticks) of every record of a counter-card stream."""
    with open(path, "rb") as f:
        data = f.read()
    out = []
    for off in range(32, len(data), 16):
        sync, kind, _channel, seq, value = struct.unpack_from("<BBHII", data, off)
        if sync != 0xA5 or kind != 2:
            fail("recording: bad record at byte %d" % off)
        out.append((seq, value))
    return out


def decoded_frames(db, log):
    """(frame definition, decoded signals, received length) per logged frame."""
    out = []
    for msg in can.CanutilsLogReader(log):
        frame = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id, extended=msg.is_extended_id))
        if frame is None:
            fail("%s: id 0x%X is not in the DBC" % (log, msg.arbitration_id))
        if frame.is_fd != msg.is_fd:
            fail("%s: %s is %s in the DBC, the frame is %s" % (log, frame.name, frame.is_fd, msg.is_fd))
        data = bytes(msg.data).ljust(frame.size, b"\0")
        signals = {name: s.raw_value for name, s in frame.decode(data).items()}
        phys = {name: s.phys_value for name, s in frame.decode(data).items()}
        out.append((frame, signals, phys, len(msg.data)))
    return out


def ticks_from_dbc(frames, fd):
    edges = []
    for frame, raw, _phys, length in frames:
        k = raw["k"] if fd else length - 4
        if not 1 <= k <= (50 if fd else 4):
            fail("%s: k = %d" % (frame.name, k))
        n = raw["n_1"]
        counts = [n]
        for j in range(2, k + 1):
            n += raw["delta_%d" % j]
            counts.append(n)
        seq = raw["sequence"]
        edges += [((seq + i) % (2 ** (32 if fd else 16)), c) for i, c in enumerate(counts)]
    return edges


def check_ticks(db, exe, work):
    truth = recorded_ticks(canplay(exe, work, "edges.tcnt"))
    for fd, args in ((False, ["--id", "0x120"]), (True, ["--fd", "--brs", "--id", "0x121"])):
        frames = decoded_frames(db, canplay(exe, work, "ticks-%s.log" % ("fd" if fd else "classic"), *args))
        got = ticks_from_dbc(frames, fd)
        want = [(seq % (2 ** (32 if fd else 16)), ticks) for seq, ticks in truth]
        if got != want:
            first = next(i for i, (a, b) in enumerate(zip(got, want + [None] * len(got))) if a != b)
            fail("ticks %s: edge %d decodes as %s, the encoder sent %s (%d vs %d edges)"
                 % ("FD" if fd else "classic", first, got[first] if first < len(got) else None,
                    want[first] if first < len(want) else None, len(got), len(want)))
        print("ticks %s: %d frames, %d edges decoded with the DBC = the %d edges sent"
              % ("FD" if fd else "classic", len(frames), len(got), len(want)), flush=True)


def ias_from_dbc(frames, fd, width):
    samples = {}
    expected_index = None
    for frame, raw, phys, length in frames:
        k = raw["k"] if fd else (length - 2) // width
        index = raw["sample_index"]
        if expected_index is not None and index != expected_index:
            fail("%s: sample index %d, expected %d" % (frame.name, index, expected_index))
        expected_index = (index + k) % (2 ** (32 if fd else 16))
        for j in range(1, k + 1):
            samples[index + j - 1] = phys["ias_%d" % j]
    return samples


def check_ias(db, exe, work):
    runs = {}
    for fd in (False, True):
        for payload, width, ident in (("ias_i16", 2, 0x130), ("ias_f32", 4, 0x140)):
            ident += 1 if fd else 0
            args = ["--payload", payload, "--id", hex(ident)] + (["--fd"] if fd else [])
            frames = decoded_frames(db, canplay(exe, work, "%s-%s.log" % (payload, fd), *args))
            runs[(payload, fd)] = ias_from_dbc(frames, fd, width)
    for fd in (False, True):
        i16, f32 = runs[("ias_i16", fd)], runs[("ias_f32", fd)]
        common = sorted(set(i16) & set(f32))
        if len(common) < 100 or len(common) != len(f32):
            fail("IAS %s: %d samples in common of %d (f32), %d (i16)" % (fd, len(common), len(f32), len(i16)))
        worst = max(abs(float(i16[i]) - float(f32[i])) for i in common)
        # half an i16 step, plus the f32 rounding of a value near 30 rad/s (half an ulp: 1.9e-6)
        if worst > 0.0005 + 2e-6 or not all(20.0 < float(f32[i]) < 35.0 for i in common):
            fail("IAS %s: i16 and f32 differ by up to %.6f rad/s (quantum 0.001)" % (fd, worst))
        print("IAS %s: %d samples, i16 (scale 0.001) and f32 agree within %.6f rad/s"
              % ("FD" if fd else "classic", len(common), worst), flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--canplay", required=True)
    p.add_argument("--dbc", required=True)
    p.add_argument("--work-dir", required=True)
    args = p.parse_args()
    os.makedirs(args.work_dir, exist_ok=True)
    db = canmatrix.formats.loadp_flat(args.dbc)
    if db is None or not db.frames:
        fail("no messages in " + args.dbc)
    check_ticks(db, args.canplay, args.work_dir)
    check_ias(db, args.canplay, args.work_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
