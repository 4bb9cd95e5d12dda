#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Soak, fleet and channel-scale runs of torsiond on the virtual gearbox (docs/operations.md,
"Capacity"). A benchmark script, not a test: it prints one JSON report and judges nothing
beyond what it measures.

  scale.py soak     --build B [--minutes 10] [--channels 8] [--speed 10]
      one daemon, N channels at `speed` times the paper's edge rate, one subscriber for the whole
      run and others joining and leaving; RSS over time, loss, p99 latency window end -> subscriber.
  scale.py fleet    --build B [--daemons 16] [--channels 4] [--subscribers 4] [--seconds 120]
      many daemons, each with its own node name, on one domain; discovery time, CPU per daemon, loss.
  scale.py channels --build B [--counts 8,16,32,64] [--seconds 60] [--warmup 15] [--cpu 0]
      one daemon pinned to one core with N channels at the paper's rate: p99 latency and drops per N.

--source picks what feeds the channels: `counter_card` (the default: every channel replays, in
real time at `speed` and looped, one recorded counter-card file of the healthy virtual gearbox's
encoder edges, so the daemon's work is what it is on a rig reading a card's records) or
`simulator` (the virtual gearbox and its virtual encoder run inside the daemon, so their cost
is in the daemon's CPU too: about 3 % of a core per channel at 1x on the development VM).

Every run is inside a private network namespace (re-executed under `unshare -n` with lo up), and
every participant uses the embedded loopback profile. Loss is counted as the windows a channel's
Status says it published (`windows`) that the subscriber never received, beyond what Status itself
reports as skipped or dropped.
"""
import argparse
import binascii
import csv
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOMAIN = 90  # not a test's: the test suite uses 100..230


def in_private_netns():
    with open("/proc/net/dev") as f:
        return [line.split(":")[0].strip() for line in f.readlines()[2:]] == ["lo"]


def reexec_in_netns():
    cmd = ["unshare", "-n", "sh", "-c", 'ip link set lo up && exec "$@"', "netns", sys.executable, *sys.argv]
    return subprocess.run(cmd).returncode


def counter_file(build, work, seconds=20.0):
    """A counter-card record file (docs/counter-card-format.md, kind 2: tick differences) of the
    healthy virtual gearbox's encoder edges, from torsion-sim --edges."""
    edges, out = os.path.join(work, "edges.csv"), os.path.join(work, "edges.tcnt")
    subprocess.run([os.path.join(build, "tools", "torsion-sim", "torsion-sim"), "--fault", "none", "--seconds",
                    str(seconds), "--edges", edges, "--no-progress"], check=True, stdout=subprocess.DEVNULL)
    lines, clock = 5000, 80000000
    with open(edges) as f, open(out, "wb") as o:
        first = f.readline()  # "# lines_per_rev=5000 counter_clock_hz=80000000"
        for word in first.split():
            if word.startswith("lines_per_rev="):
                lines = int(word.split("=")[1])
            if word.startswith("counter_clock_hz="):
                clock = int(float(word.split("=")[1]))
        o.write(b"TCNT" + struct.pack("<HHIIqII", 1, 32, clock, lines, 0, 1, 0))
        for row in csv.DictReader(f):
            body = struct.pack("<BBHIIH", 0xA5, 2, 0, int(row["edge_index"]) & 0xFFFFFFFF, int(row["ticks"]), 0)
            o.write(body + struct.pack("<H", binascii.crc_hqx(body, 0xFFFF)))  # CRC-16/CCITT-FALSE
    os.remove(edges)
    return out


def source_config(kind, i, speed, loop_s, counter_path):
    if kind == "counter_card":
        return {"name": "card%d" % i, "plugin": "counter_card",
                "options": {"path": counter_path, "mode": "file", "kind": "ticks", "replay": "realtime", "loop": True,
                            "speed_factor": speed}}
    return None


def daemon_config(build, node, partition, channels, speed, state_dir, loop_s=20.0, source="simulator",
                  counter_path=None):
    """configs/torsiond.json with `channels` sources and channels named <node>-ch0.. (the
    indicators' key is the channel name alone: rigs sharing a partition need distinct names).
    Simulator sources replay a loop of the model, so the model's own cost stays out; counter-card
    sources replay `counter_path`."""
    with open(os.path.join(ROOT, "configs", "torsiond.json")) as f:
        doc = json.load(f)
    src0, ch0 = doc["sources"][0], doc["channels"][0]
    doc["sources"], doc["channels"] = [], []
    for i in range(channels):
        src = source_config(source, i, speed, loop_s, counter_path) or json.loads(json.dumps(src0))
        if source == "simulator":
            src["name"] = "sim%d" % i
            src["options"].update({"faults": [], "seed": 7 + i, "speed_factor": speed, "loop_s": loop_s})
        ch = json.loads(json.dumps(ch0))
        ch["name"], ch["source"] = "%s-ch%d" % (node, i), src["name"]
        doc["sources"].append(src)
        doc["channels"].append(ch)
    doc["plugin_dir"] = os.path.join(build, "plugins", "modules")
    doc["log_level"] = "warn"
    doc["state_dir"] = state_dir
    doc["dds"].update({"domain_id": DOMAIN, "partition": partition, "node": node})
    return doc


class Proc:
    """A child process with its CPU time and RSS sampled from /proc."""

    def __init__(self, argv, stdout, cpu=None):
        if cpu is not None:
            argv = ["taskset", "-c", str(cpu), *argv]
        self.popen = subprocess.Popen(argv, stdout=stdout, stderr=subprocess.DEVNULL)

    def rss_kib(self):
        try:
            with open("/proc/%d/status" % self.popen.pid) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        return int(line.split()[1])
        except OSError:
            return None
        return None

    def cpu_s(self):
        try:
            with open("/proc/%d/stat" % self.popen.pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        except OSError:
            return None

    def stop(self):
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGINT)
            try:
                self.popen.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.popen.kill()
                self.popen.wait()


def start_daemon(args, work, node, partition, channels, speed, cpu=None, source="simulator", counter_path=None):
    state = os.path.join(work, node + "-state")
    os.makedirs(state, exist_ok=True)
    path = os.path.join(work, node + ".json")
    with open(path, "w") as f:
        json.dump(daemon_config(args.build, node, partition, channels, speed, state, source=source,
                                counter_path=counter_path), f)
    return Proc([os.path.join(args.build, "daemon", "app", "torsiond"), "--config", path, "--log-level", "warn"],
                subprocess.DEVNULL, cpu)


def start_sub(args, work, name, partition, topic, extra=()):
    out = open(os.path.join(work, name + ".jsonl"), "w")
    argv = [os.path.join(args.build, "tools", "torsion-sub", "torsion-sub"), "--json", "--topic", topic,
            "--domain", str(DOMAIN), "--partition", partition, *extra]
    return Proc(argv, out), out.name


def read_jsonl(path):
    out = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("{"):
                try:
                    out.append(json.loads(line))
                except ValueError:
                    pass  # the last line of a subscriber stopped mid-write
    return out


def percentile(values, q):
    if not values:
        return None
    v = sorted(values)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]


def loss_report(indicators, statuses):
    """Per node and channel: windows Status says were published vs received by the subscriber."""
    last = {}
    for s in statuses:
        for c in s.get("channels", []):
            last[(s["node"], c["name"])] = c
    got = {}
    for s in indicators:
        got.setdefault(s["channel"], set()).add(s["window_index"])
    report, lost_total = {}, 0
    for (node, name), c in sorted(last.items()):
        received = got.get(name, set())
        lo = min(received) if received else 0
        hi = max(received) if received else -1
        missing = sum(1 for w in range(lo, hi + 1) if w not in received)  # within the received span
        lost_total += missing
        report["%s/%s" % (node, name)] = {
            "status_windows": c["windows"], "status_windows_skipped": c["windows_skipped"],
            "status_drops": c["drops"], "received": len(received), "missing_in_span": missing}
    return report, lost_total


def latencies_ms(indicators, skip_first=3):
    """Window end -> subscriber, leaving out each channel's first windows: the first one fits the
    LP model and the MED filter held for the rest (a one-off seconds long), and the queue it
    built drains over the next ones. They are reported apart as the start-up."""
    seen, steady, startup = {}, [], []
    for s in indicators:
        if s.get("window_end_ns", 0) <= 0 or "received_ns" not in s:
            continue
        n = seen.get(s["channel"], 0)
        seen[s["channel"]] = n + 1
        (startup if n < skip_first else steady).append((s["received_ns"] - s["window_end_ns"]) / 1e6)
    return steady, (max(startup) if startup else None)


def soak(args, work):
    partition = "soak"
    counter_path = counter_file(args.build, work) if args.source == "counter_card" else None
    daemon = start_daemon(args, work, "soak", partition, args.channels, args.speed, source=args.source,
                          counter_path=counter_path)
    main_sub, main_out = start_sub(args, work, "indicators", partition, "indicators")
    status_sub, status_out = start_sub(args, work, "status", partition, "status")
    rss, churned, stop = [], [0], threading.Event()

    def churn():  # a subscriber joins for 5 s, leaves, and the next one joins
        while not stop.is_set():
            p, _ = start_sub(args, work, "churn", partition, "spectra", ("--timeout", "5"))
            p.popen.wait()
            churned[0] += 1

    threading.Thread(target=churn, daemon=True).start()
    t0 = time.monotonic()
    while time.monotonic() - t0 < args.minutes * 60:
        time.sleep(10)
        rss.append({"t_s": round(time.monotonic() - t0), "rss_kib": daemon.rss_kib()})
    cpu = daemon.cpu_s()
    stop.set()
    for p in (main_sub, status_sub):
        p.stop()
    daemon.stop()
    ind, st = read_jsonl(main_out), read_jsonl(status_out)
    loss, lost = loss_report(ind, st)
    lat, startup_max = latencies_ms(ind)
    steady = [r["rss_kib"] for r in rss if r["t_s"] >= 60 and r["rss_kib"]]
    return {"run": "soak", "source": args.source, "minutes": args.minutes, "channels": args.channels,
            "speed_factor": args.speed,
            "windows_received": len(ind), "subscribers_churned": churned[0],
            "latency_ms_window_end_to_subscriber": {"p50": percentile(lat, 0.5), "p99": percentile(lat, 0.99),
                                                   "max": max(lat) if lat else None,
                                                   "startup_max": startup_max},
            "rss_kib_after_60s": {"min": min(steady) if steady else None, "max": max(steady) if steady else None},
            "rss_kib_series": rss, "daemon_cpu_s": cpu, "missing_windows_total": lost, "per_channel": loss}


def discovery_time_s(args, partition, expected_nodes):
    """Seconds from a new subscriber's start until Status has arrived from every daemon."""
    t0 = time.monotonic()
    argv = [os.path.join(args.build, "tools", "torsion-sub", "torsion-sub"), "--json", "--topic", "status",
            "--domain", str(DOMAIN), "--partition", partition, "--timeout", "60"]
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    seen = set()
    for line in p.stdout:
        try:
            seen.add(json.loads(line)["node"])
        except (ValueError, KeyError):
            continue
        if len(seen) >= expected_nodes:
            break
    p.kill()
    p.wait()
    return round(time.monotonic() - t0, 3) if len(seen) >= expected_nodes else None, len(seen)


def fleet(args, work):
    partition = "fleet"
    t_start = time.monotonic()
    counter_path = counter_file(args.build, work) if args.source == "counter_card" else None
    daemons = [start_daemon(args, work, "rig%02d" % i, partition, args.channels, 1.0, source=args.source,
                            counter_path=counter_path) for i in range(args.daemons)]
    first_all, nodes_seen = discovery_time_s(args, partition, args.daemons)
    subs = [start_sub(args, work, "fleet-sub%d" % i, partition, "indicators") for i in range(args.subscribers)]
    status_sub, status_out = start_sub(args, work, "fleet-status", partition, "status")
    time.sleep(5)
    late_join, _ = discovery_time_s(args, partition, args.daemons)  # a dashboard opened on a running fleet
    cpu0 = [d.cpu_s() for d in daemons]
    time.sleep(args.seconds)
    cpu1 = [d.cpu_s() for d in daemons]
    rss = [d.rss_kib() for d in daemons]
    for p, _ in subs:
        p.stop()
    status_sub.stop()
    for d in daemons:
        d.stop()
    st = read_jsonl(status_out)
    per_sub = []
    for _, out in subs:
        ind = read_jsonl(out)
        _, lost = loss_report(ind, st)
        lat, _ = latencies_ms(ind)
        per_sub.append({"windows_received": len(ind), "missing_windows": lost, "p99_ms": percentile(lat, 0.99)})
    cpu_pct = [round(100 * (b - a) / args.seconds, 1) for a, b in zip(cpu0, cpu1) if a is not None and b is not None]
    return {"run": "fleet", "source": args.source, "daemons": args.daemons, "channels_each": args.channels,
            "subscribers": args.subscribers, "measured_s": args.seconds,
            "discovery_s_from_fleet_start": first_all, "nodes_seen": nodes_seen,
            "discovery_s_new_subscriber_on_running_fleet": late_join,
            "fleet_start_to_measurement_s": round(time.monotonic() - t_start - args.seconds, 1),
            "daemon_cpu_percent": {"min": min(cpu_pct), "max": max(cpu_pct), "mean": round(sum(cpu_pct) / len(cpu_pct), 1)},
            "daemon_rss_kib": {"min": min(r for r in rss if r), "max": max(r for r in rss if r)},
            "subscribers_report": per_sub}


def channels(args, work):
    results = []
    counter_path = counter_file(args.build, work) if args.source == "counter_card" else None
    for n in [int(x) for x in args.counts.split(",")]:
        partition = "scale%d" % n
        daemon = start_daemon(args, work, "scale%d" % n, partition, n, 1.0, cpu=args.cpu, source=args.source,
                              counter_path=counter_path)
        sub, out = start_sub(args, work, "scale%d-ind" % n, partition, "indicators")
        status_sub, status_out = start_sub(args, work, "scale%d-status" % n, partition, "status")
        time.sleep(args.warmup)  # start-up: every channel fits its LP model and MED filter once
        cpu0, t0, t0_ns = daemon.cpu_s(), time.monotonic(), time.time_ns()
        time.sleep(args.seconds)
        cpu1, dt = daemon.cpu_s(), time.monotonic() - t0
        for p in (sub, status_sub):
            p.stop()
        daemon.stop()
        ind = [s for s in read_jsonl(out)]
        st = read_jsonl(status_out)
        _, lost = loss_report(ind, st)
        # Latency of the windows that ended in the measured span; the start-up's are apart.
        lat, _ = latencies_ms([s for s in ind if s.get("window_end_ns", 0) >= t0_ns], skip_first=0)
        startup, _ = latencies_ms([s for s in ind if 0 < s.get("window_end_ns", 0) < t0_ns], skip_first=0)
        final = {}
        for s in st:
            for c in s.get("channels", []):
                final[c["name"]] = c
        results.append({"channels": n, "cpu_core_percent": round(100 * (cpu1 - cpu0) / dt, 1),
                        "p50_ms": percentile(lat, 0.5), "p99_ms": percentile(lat, 0.99),
                        "max_ms": max(lat) if lat else None, "windows_measured": len(lat),
                        "startup_max_ms": max(startup) if startup else None,
                        "windows_received": len(ind), "missing_windows": lost,
                        "windows_skipped": sum(c["windows_skipped"] for c in final.values()),
                        "ring_drops": sum(sum(c["drops"].values()) for c in final.values())})
        print(json.dumps(results[-1]), file=sys.stderr, flush=True)
    return {"run": "channels", "source": args.source, "pinned_cpu": args.cpu, "warmup_s": args.warmup,
            "measured_s": args.seconds,
            "results": results}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", choices=("soak", "fleet", "channels"))
    p.add_argument("--build", default="build")
    p.add_argument("--minutes", type=float, default=10.0)
    p.add_argument("--channels", type=int, default=None)
    p.add_argument("--speed", type=float, default=10.0)
    p.add_argument("--daemons", type=int, default=16)
    p.add_argument("--subscribers", type=int, default=4)
    p.add_argument("--seconds", type=float, default=None)
    p.add_argument("--counts", default="8,16,32,64")
    p.add_argument("--cpu", type=int, default=0)
    p.add_argument("--source", choices=("simulator", "counter_card"), default="counter_card")
    p.add_argument("--warmup", type=float, default=15.0, help="channels: seconds before the measured span")
    args = p.parse_args()
    args.build = os.path.abspath(args.build)
    if not os.access(os.path.join(args.build, "daemon", "app", "torsiond"), os.X_OK):
        print("scale.py: no %s/daemon/app/torsiond (build first)" % args.build, file=sys.stderr)
        return 2
    if not in_private_netns():
        return reexec_in_netns()
    if args.channels is None:
        args.channels = 8 if args.run == "soak" else 4
    if args.seconds is None:
        args.seconds = 120.0 if args.run == "fleet" else 60.0
    with tempfile.TemporaryDirectory(prefix="torsion-scale-") as work:
        report = {"soak": soak, "fleet": fleet, "channels": channels}[args.run](args, work)
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
