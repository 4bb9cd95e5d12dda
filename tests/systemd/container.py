# SPDX-License-Identifier: Apache-2.0
"""A Debian root booted with systemd-nspawn and driven with nsenter into its PID 1.

The container is booted with `--private-network` (loopback only: DDS inside cannot leave it),
`--register=no` and `--keep-unit` (no machined or host systemd is needed), so `machinectl` and
`systemd-run -M` are not available; every command runs as `nsenter -t <container PID 1> -a`
with a clean environment.
"""

import os
import signal
import subprocess
import time

PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


class Refused(Exception):
    """systemd-nspawn could not boot the root on this machine (the test skips)."""


class Container:
    def __init__(self, root, log_path, machine):
        self.root = root
        self.log_path = log_path
        self.machine = machine
        self.nspawn = None
        self.pid1 = None

    def boot(self, timeout_s=90.0):
        """Starts systemd-nspawn -b and waits until the container's systemd has finished booting."""
        self.log = open(self.log_path, "wb")
        cmd = ["systemd-nspawn", "-D", self.root, f"--machine={self.machine}", "--private-network",
               "--register=no", "--keep-unit", "-b"]
        self.nspawn = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout_s
        while self.pid1 is None:
            if self.nspawn.poll() is not None:
                raise Refused(f"systemd-nspawn exited with {self.nspawn.returncode} before the container's "
                              f"systemd ran: {self.log_tail()}")
            if time.monotonic() > deadline:
                raise RuntimeError(f"no systemd in the container after {timeout_s:.0f} s: {self.log_tail()}")
            self.pid1 = self._find_pid1()
            time.sleep(0.1)
        # Until systemd has its private socket, systemctl prints nothing (or "offline"): ask again.
        state = ""
        while state not in ("running", "degraded"):
            if self.nspawn.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"the container's systemd did not finish booting (state '{state}'): "
                                   f"{self.log_tail()}")
            left = max(1.0, deadline - time.monotonic())
            state = self.run("systemctl", "is-system-running", "--wait", check=False, timeout=left).stdout.strip()
            if state not in ("running", "degraded"):
                time.sleep(0.2)
        return state

    def _find_pid1(self):
        """The container's PID 1 as seen from the host: the nspawn child that runs systemd."""
        try:
            with open(f"/proc/{self.nspawn.pid}/task/{self.nspawn.pid}/children") as f:
                children = f.read().split()
            for pid in children:
                with open(f"/proc/{pid}/comm") as f:
                    if f.read().strip() == "systemd":
                        return int(pid)
        except OSError:
            pass  # nspawn is still setting up (or already gone: boot() sees that)
        return None

    def run(self, *argv, check=True, timeout=60.0, input=None):
        """Runs argv inside the container (all of PID 1's namespaces, its root) as root."""
        cmd = ["nsenter", "-t", str(self.pid1), "-a", "-r", "-w", "--",
               "env", "-i", f"PATH={PATH}", "LANG=C.UTF-8", "SYSTEMD_PAGER=", "SYSTEMD_COLORS=0", *argv]
        res = subprocess.run(cmd, input=input, capture_output=True, text=True, timeout=timeout)
        if check and res.returncode != 0:
            raise RuntimeError(f"in the container: {' '.join(argv)} exited {res.returncode}: "
                               f"{res.stderr.strip() or res.stdout.strip()}")
        return res

    def popen(self, *argv):
        """Starts argv inside the container; stdout and stderr are pipes."""
        cmd = ["nsenter", "-t", str(self.pid1), "-a", "-r", "-w", "--",
               "env", "-i", f"PATH={PATH}", "LANG=C.UTF-8", *argv]
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def show(self, unit, *props):
        """systemctl show's properties of unit, as strings."""
        out = self.run("systemctl", "show", unit, *[f"--property={p}" for p in props]).stdout
        return dict(line.split("=", 1) for line in out.splitlines() if "=" in line)

    def shutdown(self, timeout_s=30.0):
        """Halts the container (nspawn turns SIGTERM into a clean shutdown), else kills it."""
        if self.nspawn is None or self.nspawn.poll() is not None:
            return
        self.nspawn.send_signal(signal.SIGTERM)
        try:
            self.nspawn.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.nspawn.kill()
            self.nspawn.wait()
        self.log.close()

    def log_tail(self, lines=5):
        self.log.flush()
        with open(self.log_path, "rb") as f:
            tail = f.read().decode(errors="replace").strip().splitlines()[-lines:]
        return " | ".join(tail)

    def host_path(self, path):
        """A path inside the container as the host sees it (the root is a plain directory)."""
        return os.path.join(self.root, path.lstrip("/"))
