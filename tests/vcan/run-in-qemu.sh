#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs test commands where a vcan0 interface exists: natively in a private network namespace when
# the host kernel has CAN, otherwise inside a QEMU guest (TCG, no network device) booted from the
# Debian kernel that fetch-kernel.sh unpacked. Exit status: that of the first failing command, 0
# when all pass; 1 when the harness itself cannot run (missing kernel, qemu, boot failure,
# timeout) — never 0 unless the tests really ran.
#
# Usage: run-in-qemu.sh --kernel-dir DIR --work-dir DIR [--timeout S] [--mode auto|qemu|native]
#          [--probe EXE] [--bin ELF]... [--file PATH]... --run 'CMD ARGS' [--run ...]
#   --bin   an executable or shared module to copy into the guest at the same absolute path,
#           with every library ldd lists (the first word of each --run is added automatically)
#   --file  a file or folder to copy into the guest at the same absolute path
#   --probe a program that exits 0 when a PF_CAN socket can be opened (selects native mode)
#   --run   a command line (words split on blanks; no quoting inside)
# The guest sees TORSION_VCAN_IF=vcan0 and TORSION_VCAN_GUEST=1; each run prints
# "TORSION_VCAN_RUN <n> rc=<rc>", and the last line is the marker "TORSION_VCAN_RESULT=<rc>".
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
kernel_dir="" work="" timeout_s=150 mode=auto probe=""
bins=() files=() runs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --kernel-dir) kernel_dir=$2; shift 2 ;;
    --work-dir) work=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --probe) probe=$2; shift 2 ;;
    --bin) bins+=("$2"); shift 2 ;;
    --file) files+=("$2"); shift 2 ;;
    --run) runs+=("$2"); shift 2 ;;
    *) echo "run-in-qemu: unknown argument '$1'" >&2; exit 1 ;;
  esac
done
[ ${#runs[@]} -gt 0 ] || { echo "run-in-qemu: nothing to --run" >&2; exit 1; }
[ -n "$work" ] || { echo "run-in-qemu: --work-dir is required" >&2; exit 1; }

harness_fail() { echo "run-in-qemu: HARNESS FAILURE: $*" >&2; exit 1; }

# ---- native: the host kernel has CAN and lets us make vcan0 in a namespace of our own ----------
native_possible() {
  [ -n "$probe" ] && [ -x "$probe" ] && "$probe" >/dev/null 2>&1 || return 1
  unshare -n sh -c 'ip link add dev vcan0 type vcan && ip link set vcan0 up' >/dev/null 2>&1
}
if [ "$mode" = native ] || { [ "$mode" = auto ] && native_possible; }; then
  echo "run-in-qemu: the host has CAN: running natively in a private network namespace"
  script='ip link add dev vcan0 type vcan && ip link set vcan0 up || exit 1
          rc=0; n=0
          for cmd in "$@"; do n=$((n+1)); sh -c "$cmd"; r=$?; echo "TORSION_VCAN_RUN $n rc=$r"
            [ $rc -ne 0 ] || rc=$r; done
          echo "TORSION_VCAN_RESULT=$rc"; exit $rc'
  TORSION_VCAN_IF=vcan0 exec unshare -n sh -c "$script" native-vcan "${runs[@]}"
fi

# ---- QEMU ---------------------------------------------------------------------------------------
[ -n "$kernel_dir" ] || harness_fail "--kernel-dir is required"
if ! "$here/fetch-kernel.sh" "$kernel_dir"; then
  harness_fail "no test kernel in $kernel_dir (it is fetched at build time by target vcan_kernel; \
$(cat "$kernel_dir/fetch-error.txt" 2>/dev/null || true))"
fi
qemu=$(command -v qemu-system-x86_64) || harness_fail "qemu-system-x86_64 not found (package qemu-system-x86)"
busybox=""
for b in /bin/busybox /usr/bin/busybox; do
  if [ -x "$b" ] && ! ldd "$b" >/dev/null 2>&1; then busybox=$b; break; fi   # static only
done
[ -n "$busybox" ] || harness_fail "a static busybox is needed (package busybox-static)"
if command -v cpio >/dev/null; then cpio=(cpio); else cpio=("$busybox" cpio); fi

rm -rf "$work"
mkdir -p "$work/root"/{bin,dev,proc,sys,tmp,modules,etc}
work=$(cd "$work" && pwd)
root=$work/root
cp "$busybox" "$root/bin/busybox"
cp "$kernel_dir"/modules/*.ko "$root/modules/"

copy_elf() {   # copy an ELF and its libraries at their absolute paths; debug info dropped
  local src=$1 dst lib
  src=$(readlink -f "$src")
  [ -f "$src" ] || harness_fail "$1 does not exist (is it built?)"
  dst=$root$src
  [ -e "$dst" ] && return 0
  mkdir -p "$(dirname "$dst")"
  objcopy --strip-debug "$src" "$dst" 2>/dev/null || cp "$src" "$dst"
  chmod --reference="$src" "$dst"
  # "libx.so => /path (0x..)" and "/lib64/ld-linux-x86-64.so.2 (0x..)"
  for lib in $(ldd "$src" 2>/dev/null | sed -n -e 's/.*=> \(\/[^ ]*\) .*/\1/p' -e 's/^[[:space:]]*\(\/[^ ]*\) .*/\1/p'); do
    if [ ! -e "$root$lib" ]; then
      mkdir -p "$root$(dirname "$lib")"
      cp -L "$lib" "$root$lib"
    fi
  done
}
for r in "${runs[@]}"; do set -- $r; case "$1" in /*) bins+=("$1") ;; esac; done   # not applets
for b in "${bins[@]}"; do copy_elf "$b"; done
for f in "${files[@]}"; do
  [ -e "$f" ] || harness_fail "--file $f does not exist"
  f=$(readlink -f "$f")
  mkdir -p "$root$(dirname "$f")"
  cp -a "$f" "$root$(dirname "$f")/"
done

{
  echo '#!/bin/busybox sh'
  echo '/bin/busybox --install -s /bin'
  echo 'export PATH=/bin:/sbin:/usr/bin:/usr/sbin HOME=/tmp TMPDIR=/tmp TORSION_VCAN_IF=vcan0 TORSION_VCAN_GUEST=1'
  echo 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev;'
  echo 'ip link set lo up'
  echo 'fail() { echo "TORSION_VCAN_SETUP_FAILED: $*"; echo "TORSION_VCAN_RESULT=200"; poweroff -f; }'
  while read -r m; do echo "insmod /modules/$m.ko || fail insmod $m"; done <"$kernel_dir/modules.order"
  echo 'ip link add dev vcan0 type vcan || fail ip link add vcan0'
  echo 'ip link set vcan0 up || fail ip link set vcan0 up'
  echo 'echo TORSION_VCAN_BOOTED'
  echo 'rc=0'
  n=0
  for r in "${runs[@]}"; do
    n=$((n + 1))
    echo "cd /tmp; $r; r=\$?; echo \"TORSION_VCAN_RUN $n rc=\$r\"; [ \$rc -ne 0 ] || rc=\$r"
  done
  echo 'echo "TORSION_VCAN_RESULT=$rc"'
  echo 'poweroff -f'
} >"$root/init"
chmod 755 "$root/init"

(cd "$root" && find . | LC_ALL=C sort | "${cpio[@]}" -o -H newc 2>/dev/null) | gzip -1 >"$work/initrd.gz"
echo "run-in-qemu: initramfs $(du -h "$work/initrd.gz" | cut -f1), booting $(cat "$kernel_dir/kernel.stamp") under TCG"

start=$(date +%s.%N)
set +e
timeout -k 5 "$timeout_s" "$qemu" -accel tcg -cpu max -m 512 -smp 1 \
  -kernel "$kernel_dir/vmlinuz" -initrd "$work/initrd.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3" \
  -nographic -monitor none -serial stdio -nic none -no-reboot </dev/null 2>"$work/qemu.stderr" |
  tr -d '\r' | sed -u -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1b[()][A-Za-z0-9]//g' -e 's/\x1b[A-Za-z=>]//g' |
  tee "$work/console.log"
qemu_rc=${PIPESTATUS[0]}
set -e
end=$(date +%s.%N)
echo "run-in-qemu: guest ran $(awk "BEGIN{printf \"%.1f\", $end-$start}") s (qemu exit $qemu_rc)"

booted_at=$(grep -c 'TORSION_VCAN_BOOTED' "$work/console.log" || true)
marker=$(grep -o 'TORSION_VCAN_RESULT=[0-9]*' "$work/console.log" | tail -n1 || true)
if [ -z "$marker" ]; then
  [ "$qemu_rc" -ne 124 ] || harness_fail "guest did not finish within ${timeout_s} s"
  [ "$booted_at" -gt 0 ] || harness_fail "guest did not boot (qemu exit $qemu_rc: $(head -c 500 "$work/qemu.stderr"))"
  harness_fail "guest printed no result marker (qemu exit $qemu_rc)"
fi
rc=${marker#TORSION_VCAN_RESULT=}
[ "$rc" != 200 ] || harness_fail "guest set-up failed: $(grep -o 'TORSION_VCAN_SETUP_FAILED.*' "$work/console.log")"
exit "$rc"
