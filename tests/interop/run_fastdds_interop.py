#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Cross-vendor test: torsiond (Cyclone DDS) on the virtual gearbox, torsion-sub and a Fast DDS
subscriber generated from the shipped IDL, all on loopback inside a private network namespace.

Checks (docs/topics.md, "Other DDS implementations"):
  - the Fast DDS subscriber receives indicators and status, and every sample that both
    subscribers received (same channel and window, same node and timestamp) is identical in
    every field, the source timestamp included;
  - Fast DDS stayed on loopback: all its UDP sockets are bound to 127.0.0.1 and it joined no
    multicast group;
  - when torsiond stops (SIGINT) its writers and participant leave explicitly ("removed"),
    not by lease expiry ("dropped"); the delays are printed. The Fast DDS subscriber waits, after
    the writers' disposals, for the participant's too (it once exited between the two, and the
    run read as a lease expiry). The participant's disposal goes out once, best-effort (SPDP,
    RTPS 2.2 section 8.5.3), so one lost packet on a loaded machine ends in lease expiry even
    when everything is right: a lease expiry runs the scenario once more, and two in a row fail
    (without the key hash Fast DDS ignores the disposals every time).
Exit 0 on success, 1 on a failed check (with the reason).
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

INDICATORS = 6
STATUS = 4
IGNORED = {"received_ns"}  # reception time: each subscriber's own


def in_private_netns():
    """Only lo in this network namespace (/proc/net is per namespace; /sys may be the host's)."""
    with open("/proc/net/dev") as f:
        names = [line.split(":")[0].strip() for line in f.readlines()[2:]]
    return names == ["lo"]


def reexec_in_netns():
    """Runs this script again inside `unshare -n` (or -rn without root); None if not permitted."""
    for flags in (["-n"], ["-rn"]):
        cmd = ["unshare", *flags, "sh", "-c", 'ip link set lo up && exec "$@"', "netns",
               sys.executable, *sys.argv, "--in-netns"]
        if subprocess.run(["unshare", *flags, "true"], capture_output=True).returncode == 0:
            return subprocess.run(cmd).returncode
    return None


def fail(msg):
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def read_lines(path):
    out = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                out.append(json.loads(line))
    return out


def write_config(args, work):
    with open(args.config) as f:
        doc = json.load(f)
    doc["plugin_dir"] = args.plugin_dir
    doc["status_period_s"] = 0.5
    doc["dds"]["domain_id"] = 200 + os.getpid() % 31  # 200..230: not the other DDS tests' 100..199
    doc["dds"]["partition"] = "interop-%d" % os.getpid()
    path = os.path.join(work, "torsiond.json")
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
    return path, doc["dds"]


def differences(a, b, path=""):
    """Paths where two JSON values differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k in IGNORED:
                continue
            if k not in a or k not in b:
                out.append("%s.%s: only in %s" % (path, k, "torsion-sub" if k in a else "fast-dds"))
            else:
                out += differences(a[k], b[k], path + "." + k)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return ["%s: %d vs %d entries" % (path, len(a), len(b))]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, "%s[%d]" % (path, i))
        return out
    return [] if a == b and type(a) == type(b) else ["%s: torsion-sub %r, fast-dds %r" % (path, a, b)]


def compare(topic, key, cyclone, fastdds, minimum):
    c = {key(s): s for s in cyclone}
    f = {key(s): s for s in fastdds if s.get("topic") == topic and "event" not in s}
    common = sorted(set(c) & set(f))
    if len(common) < minimum:
        fail("%s: only %d samples received by both (torsion-sub %s, fast-dds %s)"
             % (topic, len(common), sorted(c), sorted(f)))
    for k in common:
        diff = differences(c[k], f[k])
        if diff:
            fail("%s %s differs (update tests/interop/fastdds_json.cpp when the IDL gains fields):\n  %s"
                 % (topic, k, "\n  ".join(diff)))
    print("%s: %d samples identical in torsion-sub and Fast DDS (keys %s .. %s)"
          % (topic, len(common), common[0], common[-1]), flush=True)


def socket_inodes(pid):
    inodes = set()
    for fd in os.listdir("/proc/%d/fd" % pid):
        try:
            target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    return inodes


def check_loopback_only(pid):
    """All UDP sockets of `pid` bound to 127.0.0.1, and no multicast group joined on any interface."""
    inodes = socket_inodes(pid)
    bound = []
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        with open(table) as f:
            next(f)
            for row in f:
                cols = row.split()
                if cols[9] in inodes:
                    bound.append(cols[1])
    if not bound:
        fail("no UDP socket of the Fast DDS subscriber found")
    wrong = [b for b in bound if not b.startswith("0100007F:")]
    if wrong:
        fail("Fast DDS sockets bound beyond 127.0.0.1: %s" % wrong)
    if not in_private_netns():  # the host's table lists every other program's groups too
        print("loopback: %d Fast DDS UDP sockets, all on 127.0.0.1; multicast not checked outside a "
              "private namespace" % len(bound), flush=True)
        return
    with open("/proc/net/igmp") as f:
        groups = [line.split()[0] for line in f if line.startswith("\t\t")]
    joined = [g for g in groups if g != "010000E0"]  # 224.0.0.1, every interface's all-hosts group
    if joined:
        fail("multicast groups joined (hex): %s" % joined)
    print("loopback: %d Fast DDS UDP sockets, all on 127.0.0.1; no multicast group joined" % len(bound),
          flush=True)


def wait_for(pred, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.05)
    fail("timed out after %.0f s waiting for %s" % (timeout_s, what))


class LeaseExpiry(Exception):
    """torsiond's participant left by lease expiry, not explicitly."""


def shutdown_report(events, stop_ns):
    # torsiond's participant: the one that owns the matched writers (torsion-sub's own two
    # participants, and any other in the domain, leave at other times).
    owners = {e["guid_prefix"] for e in events if e.get("event") == "writer_matched"}
    if len(owners) != 1:
        fail("the writers belong to %d participants, expected torsiond's only: %s" % (len(owners), owners))
    after = [e for e in events if "event" in e and e["received_ns"] >= stop_ns and e["guid_prefix"] in owners]
    unmatched = [e for e in after if e["event"] == "writer_unmatched"]
    topics = sorted({e["topic"] for e in unmatched})
    if topics != ["indicators", "status"]:
        fail("after SIGINT, writers left only on %s: %s" % (topics, after))
    dropped = [e for e in after if e["event"] == "participant_dropped"]
    removed = [e for e in after if e["event"] == "participant_removed"]
    if dropped or not removed:
        raise LeaseExpiry("torsiond's participant was not removed explicitly (lease expiry instead): %s"
                          % after)
    ms = lambda e: (e["received_ns"] - stop_ns) / 1e6
    print("shutdown: SIGINT -> writers unmatched after %.0f ms, participant removed after %.0f ms"
          % (max(ms(e) for e in unmatched), ms(removed[0])), flush=True)


def run(args, work):
    os.makedirs(work, exist_ok=True)
    config, dds = write_config(args, work)
    where = ["--domain", str(dds["domain_id"]), "--partition", dds["partition"]]
    logs = {n: open(os.path.join(work, n + ".log"), "w") for n in ("torsiond", "sub", "fastdds")}
    out = {n: os.path.join(work, n + ".jsonl") for n in ("indicators", "status", "fastdds")}
    daemon = subprocess.Popen([args.torsiond, "--config", config, "--log-level", "warn"],
                              stdout=logs["torsiond"], stderr=subprocess.STDOUT)
    procs = [daemon]
    try:
        fastdds = subprocess.Popen(
            [args.fastdds_sub, "--profile", args.profile, *where, "--indicators", str(INDICATORS),
             "--status", str(STATUS), "--until-unmatched", "--timeout", "150"],
            stdout=open(out["fastdds"], "w"), stderr=logs["fastdds"])
        procs.append(fastdds)
        subs = [subprocess.Popen([args.torsion_sub, "--json", "--topic", topic, "--count", str(n),
                                  "--timeout", "90", *where],
                                 stdout=open(out[topic], "w"), stderr=logs["sub"])
                for topic, n in (("indicators", INDICATORS), ("status", STATUS))]
        procs += subs
        for s in subs:
            if s.wait(timeout=120) != 0:
                fail("torsion-sub exited %d (log: %s)" % (s.returncode, work))
        samples = lambda: [e for e in read_lines(out["fastdds"]) if "topic" in e and "event" not in e]
        wait_for(lambda: len(samples()) >= INDICATORS + STATUS or fastdds.poll() is not None, 60,
                 "the Fast DDS samples")
        if fastdds.poll() is not None:
            fail("torsion-fastdds-sub exited %d early (log: %s)" % (fastdds.returncode, work))
        check_loopback_only(fastdds.pid)
        stop_ns = time.time_ns()
        daemon.send_signal(signal.SIGINT)
        if daemon.wait(timeout=30) != 0:
            fail("torsiond exited %d on SIGINT" % daemon.returncode)
        if fastdds.wait(timeout=60) != 0:
            fail("torsion-fastdds-sub exited %d (3: timeout) (log: %s)" % (fastdds.returncode, work))
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
    got = read_lines(out["fastdds"])
    compare("indicators", lambda s: (s["channel"], s["window_index"]), read_lines(out["indicators"]),
            got, INDICATORS - 2)
    compare("status", lambda s: (s["node"], s["timestamp_ns"]), read_lines(out["status"]), got, STATUS - 2)
    shutdown_report(got, stop_ns)
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("torsiond", "torsion-sub", "fastdds-sub", "config", "profile", "plugin-dir", "work-dir"):
        p.add_argument("--" + name, required=True)
    p.add_argument("--in-netns", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if not in_private_netns() and not args.in_netns:
        rc = reexec_in_netns()
        if rc is not None:
            return rc
        print("note: unshare not permitted; running in this namespace (the profiles pin loopback)")
    try:
        return run(args, os.path.join(args.work_dir, "1"))
    except LeaseExpiry as e:
        print("note: %s; running once more" % e, flush=True)
    try:
        return run(args, os.path.join(args.work_dir, "2"))
    except LeaseExpiry as e:
        fail("%s (twice in a row)" % e)


if __name__ == "__main__":
    sys.exit(main())
