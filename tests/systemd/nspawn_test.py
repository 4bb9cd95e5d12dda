#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""torsiond's installed unit under a real systemd (issue 14; docs/operations.md, "Tested under systemd").

Installs the build tree with DESTDIR into the Debian 12 root that make-rootfs.sh made, boots it
with systemd-nspawn on a private network (loopback only) and checks, in this order:
start reaches active with READY=1; torsion-sub in the container receives indicators; no restart
over 60 s; the state directory's files survive `systemctl restart` with no new teach-in; reload
with a valid config keeps the PID; reload with an invalid one is refused (ExecReload, and a bare
SIGHUP) and the service keeps running; SIGSTOP leads to a watchdog restart; stop gives result
success; the journal carries the daemon's lines with their priorities.
Exit 0 all passed, 1 a check failed, 77 skipped (not root, no Debian root, nspawn refused).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

from container import Container, Refused

SKIP = 77
UNIT = "torsiond.service"
STATE_DIR = "/var/lib/private/torsion"  # StateDirectory=torsion under DynamicUser=yes
# Files in the state directory that must survive a restart; each must exist before and after and
# not shrink (a baseline is kept as it is; a history only grows).
STATE_FILES = [
    "baseline-carrier.json",
    "history.sqlite",
]
TEACH_IN_TIMEOUT_S = 120  # 20 windows at 1.5 s, on a loaded machine
STABLE_S = 60
WATCHDOG_TIMEOUT_S = 90  # WatchdogSec=30s, then RestartSec=2s


class Checks:
    def __init__(self, c, args):
        self.c = c
        self.args = args
        self.failures = []
        self.times = {}

    def expect(self, ok, what):
        print(("ok: " if ok else "FAIL: ") + what, flush=True)
        if not ok:
            self.failures.append(what)
        return ok

    def main_pid(self):
        return int(self.c.show(UNIT, "MainPID")["MainPID"])

    def settled(self, timeout_s=20):
        """ActiveState and MainPID once the unit is out of "reloading" (RELOADING=1 until READY=1)."""
        deadline = time.monotonic() + timeout_s
        while True:
            s = self.c.show(UNIT, "ActiveState", "MainPID")
            if s["ActiveState"] != "reloading" or time.monotonic() > deadline:
                return s
            time.sleep(0.2)

    def journal(self, *filters):
        """The daemon's journal entries of this boot (JSON objects), optionally filtered."""
        out = self.c.run("journalctl", "-b", "-o", "json", "--no-pager", *filters).stdout
        return [json.loads(line) for line in out.splitlines() if line.strip()]

    def daemon_lines(self, pid):
        return [e for e in self.journal(f"_PID={pid}") if e.get("SYSLOG_IDENTIFIER") == "torsiond"]

    def wait_for_line(self, pid, text, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            hits = [e for e in self.daemon_lines(pid) if text in str(e.get("MESSAGE", ""))]
            if hits:
                return hits[0]
            time.sleep(0.5)
        return None

    def start(self):
        t0 = time.monotonic()
        res = self.c.run("systemctl", "start", UNIT, check=False, timeout=90)
        self.times["start_s"] = time.monotonic() - t0
        s = self.c.show(UNIT, "ActiveState", "SubState", "StatusText", "NRestarts", "MainPID")
        ok = res.returncode == 0 and s["ActiveState"] == "active" and s["SubState"] == "running"
        self.expect(ok, f"systemctl start: active (running) in {self.times['start_s']:.2f} s "
                        f"[{res.returncode} {s['ActiveState']}/{s['SubState']}] {res.stderr.strip()}")
        # READY=1 and STATUS= come in one message (daemon/app/notify.cpp).
        self.expect(s["StatusText"].startswith("running:"), f"READY=1 with its STATUS: '{s['StatusText']}'")
        self.expect(self.wait_for_line(int(s["MainPID"]), "torsiond ready", 5) is not None,
                    "journal: 'torsiond ready' from the main pid")
        return ok

    def subscriber(self, topic, count):
        """torsion-sub in the container, on the daemon's config (its loopback DDS profile)."""
        return self.c.popen(self.args.sub, "--topic", topic, "--count", str(count), "--timeout", "60",
                            "--config", self.args.config, "--json")

    def check_subscriber(self, proc, topic, count, is_expected):
        try:
            out, err = proc.communicate(timeout=90)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
        samples = []
        for line in out.splitlines():
            try:
                samples.append(json.loads(line))
            except ValueError:
                pass
        ok = proc.returncode == 0 and len(samples) == count and all(is_expected(s) for s in samples)
        self.expect(ok, f"torsion-sub in the container: {len(samples)} of {count} {topic} samples as expected "
                        f"(exit {proc.returncode}) {err.strip()[-300:]} {out.strip()[-300:] if not ok else ''}")

    def stable(self, pid):
        time.sleep(STABLE_S)
        s = self.c.show(UNIT, "ActiveState", "NRestarts", "MainPID")
        ok = s["ActiveState"] == "active" and s["NRestarts"] == "0" and int(s["MainPID"]) == pid
        self.expect(ok, f"no restart over {STABLE_S} s: pid {pid} -> {s['MainPID']}, NRestarts {s['NRestarts']}")
        stalls = [e for e in self.daemon_lines(pid) if "pipeline stalled" in str(e.get("MESSAGE", ""))]
        self.expect(not stalls, f"no 'pipeline stalled' in {STABLE_S} s")

    def state_files(self):
        sizes = {}
        for name in STATE_FILES:
            path = self.c.host_path(os.path.join(STATE_DIR, name))
            sizes[name] = os.path.getsize(path) if os.path.exists(path) else None
        return sizes

    def state_survives_restart(self, pid):
        deadline = time.monotonic() + TEACH_IN_TIMEOUT_S
        while None in self.state_files().values() and time.monotonic() < deadline:
            time.sleep(1)
        before = self.state_files()
        if not self.expect(None not in before.values(), f"state files in {STATE_DIR}: {before}"):
            return
        res = self.c.run("systemctl", "restart", UNIT, check=False, timeout=90)
        new_pid = self.main_pid()
        self.expect(res.returncode == 0 and new_pid != pid, f"systemctl restart: pid {pid} -> {new_pid}")
        after = self.state_files()
        for name in STATE_FILES:
            kept = after[name] is not None and after[name] >= before[name]
            self.expect(kept, f"{name} survives the restart ({before[name]} -> {after[name]} bytes)")
        loaded = self.wait_for_line(new_pid, "baseline loaded from", 10)
        self.expect(loaded is not None and "no teach-in" in loaded["MESSAGE"],
                    f"after the restart: {loaded['MESSAGE'] if loaded else 'no baseline loaded'}")
        teaching = [e["MESSAGE"] for e in self.daemon_lines(new_pid) if "teaching in" in str(e.get("MESSAGE", ""))]
        self.expect(not teaching, f"no new teach-in after the restart {teaching}")

    def write_config(self, doc):
        with open(self.c.host_path(self.args.config), "w") as f:
            f.write(doc if isinstance(doc, str) else json.dumps(doc, indent=2))

    def reload_valid(self, original):
        pid = self.main_pid()
        doc = json.loads(original)
        doc["status_period_s"] = 2.0
        self.write_config(doc)
        res = self.c.run("systemctl", "reload", UNIT, check=False, timeout=60)
        s = self.settled()
        self.expect(res.returncode == 0 and int(s["MainPID"]) == pid and s["ActiveState"] == "active",
                    f"reload with a valid config: exit {res.returncode}, {s['ActiveState']}, "
                    f"pid {pid} -> {s['MainPID']}")
        self.expect(self.wait_for_line(pid, "reloaded:", 20) is not None, "journal: 'reloaded:' from the same pid")

    def reload_invalid(self, original):
        pid = self.main_pid()
        doc = json.loads(original)
        doc["status_period_s"] = "fast"
        doc["no_such_key"] = 1
        self.write_config(doc)
        res = self.c.run("systemctl", "reload", UNIT, check=False, timeout=60)
        s = self.settled()
        self.expect(res.returncode != 0 and int(s["MainPID"]) == pid and s["ActiveState"] == "active",
                    f"reload with an invalid config refused by ExecReload: exit {res.returncode}, "
                    f"{s['ActiveState']}, pid {pid} -> {s['MainPID']}")
        # The daemon's own check, for a SIGHUP that bypasses ExecReload (kill -HUP, torsiond --reteach).
        self.c.run("systemctl", "kill", "--kill-whom=main", "--signal=SIGHUP", UNIT)
        refused = self.wait_for_line(pid, "reload refused", 20)
        s = self.settled()
        self.expect(refused is not None and int(s["MainPID"]) == pid and s["ActiveState"] == "active",
                    f"SIGHUP with an invalid config: {refused['MESSAGE'] if refused else 'no refusal logged'}; "
                    f"{s['ActiveState']}, pid {s['MainPID']}")
        self.write_config(original)

    def watchdog(self):
        pid = self.main_pid()
        restarts = int(self.c.show(UNIT, "NRestarts")["NRestarts"])
        self.c.run("systemctl", "kill", "--kill-whom=main", "--signal=SIGSTOP", UNIT)
        t0 = time.monotonic()
        new_pid = pid
        while time.monotonic() - t0 < WATCHDOG_TIMEOUT_S:
            s = self.c.show(UNIT, "ActiveState", "SubState", "MainPID", "NRestarts")
            if int(s["MainPID"]) not in (0, pid) and s["SubState"] == "running":
                new_pid = int(s["MainPID"])
                break
            time.sleep(0.5)
        self.times["watchdog_restart_s"] = time.monotonic() - t0
        self.expect(new_pid != pid and int(s["NRestarts"]) == restarts + 1,
                    f"SIGSTOP: restarted after {self.times['watchdog_restart_s']:.1f} s, pid {pid} -> {new_pid}, "
                    f"NRestarts {restarts} -> {s['NRestarts']}")
        timeouts = [e for e in self.journal("-u", UNIT) if "Watchdog timeout" in str(e.get("MESSAGE", ""))]
        self.expect(len(timeouts) == 1, f"systemd logged the watchdog timeout: {[e['MESSAGE'] for e in timeouts]}")

    def stop(self):
        t0 = time.monotonic()
        res = self.c.run("systemctl", "stop", UNIT, check=False, timeout=60)
        self.times["stop_s"] = time.monotonic() - t0
        s = self.c.show(UNIT, "ActiveState", "Result", "ExecMainStatus")
        self.expect(res.returncode == 0 and s["ActiveState"] == "inactive" and s["Result"] == "success"
                    and s["ExecMainStatus"] == "0",
                    f"systemctl stop in {self.times['stop_s']:.2f} s: {s['ActiveState']}, result {s['Result']}, "
                    f"status {s['ExecMainStatus']}")

    def journal_priorities(self):
        lines = [e for e in self.journal("-u", UNIT) if e.get("SYSLOG_IDENTIFIER") == "torsiond"]
        by_text = {}
        for e in lines:
            for text in ("torsiond ready", "reload refused", "stopped in"):
                if str(e.get("MESSAGE", "")).startswith(text):
                    by_text.setdefault(text, set()).add(e.get("PRIORITY"))
        self.expect(by_text.get("torsiond ready") == {"6"}, f"'torsiond ready' at PRIORITY 6 (info): {by_text.get('torsiond ready')}")
        self.expect(by_text.get("reload refused") == {"3"}, f"'reload refused' at PRIORITY 3 (err): {by_text.get('reload refused')}")
        self.expect(by_text.get("stopped in") == {"6"}, f"'stopped in' at PRIORITY 6 (info): {by_text.get('stopped in')}")
        doubled = [e["MESSAGE"] for e in lines if "[info]" in str(e.get("MESSAGE", "")) or "[error]" in str(e.get("MESSAGE", ""))]
        self.expect(not doubled, f"no timestamp or level printed into the messages ({len(lines)} lines) {doubled[:3]}")


def skip(reason):
    print(f"SKIP: {reason}", flush=True)
    sys.exit(SKIP)


def preconditions(args):
    if os.geteuid() != 0:
        skip("not root: systemd-nspawn needs root")
    for tool in ("systemd-nspawn", "nsenter"):
        if shutil.which(tool) is None:
            skip(f"{tool} not found (scripts/install-deps installs systemd-container and util-linux)")
    if not os.path.exists(os.path.join(args.root, "usr/lib/systemd/systemd")):
        reason = "the build made none (target systemd_nspawn_root)"
        if os.path.exists(args.root_error):
            with open(args.root_error) as f:
                reason = f.read().strip()
        skip(f"no Debian root in {args.root}: {reason}")


def install(args):
    """cmake --install with DESTDIR into the root; the last run's state and journal are removed."""
    for leftover in (STATE_DIR, "/var/lib/torsion", "/var/log/journal"):
        path = os.path.join(args.root, leftover.lstrip("/"))
        if os.path.islink(path):
            os.unlink(path)
        elif os.path.isdir(path):
            shutil.rmtree(path)
    env = dict(os.environ, DESTDIR=args.root)
    log = os.path.join(args.work_dir, "install.log")
    with open(log, "w") as f:
        res = subprocess.run([args.cmake, "--install", args.build_dir], env=env, stdout=f, stderr=subprocess.STDOUT)
    if res.returncode != 0:
        print(f"FAIL: DESTDIR={args.root} cmake --install {args.build_dir} exited {res.returncode} (see {log})")
        sys.exit(1)


def run_checks(c, args):
    k = Checks(c, args)
    with open(c.host_path(args.config)) as f:
        original = f.read()
    if not k.start():
        return k
    pid = k.main_pid()
    indicators = k.subscriber("indicators", 3)
    status = k.subscriber("status", 1)
    k.stable(pid)
    k.check_subscriber(indicators, "indicators", 3, lambda s: s.get("channel") == "carrier")
    k.check_subscriber(status, "status", 1, lambda s: "carrier" in json.dumps(s))
    k.state_survives_restart(pid)
    k.reload_valid(original)
    k.reload_invalid(original)
    k.watchdog()
    k.stop()
    k.journal_priorities()
    return k


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", required=True, help="the Debian root (make-rootfs.sh)")
    p.add_argument("--root-error", required=True, help="why the root could not be made, if it could not")
    p.add_argument("--build-dir", required=True)
    p.add_argument("--cmake", required=True)
    p.add_argument("--work-dir", required=True, help="logs of this run")
    p.add_argument("--config", required=True, help="the installed config, as the unit names it")
    p.add_argument("--sub", required=True, help="the installed torsion-sub")
    return p.parse_args()


def main():
    args = parse_args()
    preconditions(args)
    os.makedirs(args.work_dir, exist_ok=True)
    t0 = time.monotonic()
    install(args)
    c = Container(args.root, os.path.join(args.work_dir, "nspawn.log"), f"torsion-test-{os.getpid()}")
    try:
        try:
            state = c.boot()
        except Refused as e:
            skip(str(e))
        print(f"ok: container booted ({state}) in {time.monotonic() - t0:.1f} s", flush=True)
        k = run_checks(c, args)
    finally:
        c.shutdown()
    print(f"times: {json.dumps({n: round(v, 2) for n, v in k.times.items()})}, total {time.monotonic() - t0:.0f} s")
    if k.failures:
        print(f"{len(k.failures)} check(s) failed; container log: {c.log_path}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
