#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Puts a Debian kernel with CAN support into CACHE_DIR (once per build tree):
#   CACHE_DIR/vmlinuz, CACHE_DIR/modules/{can,can-raw,can-dev,vcan}.ko, CACHE_DIR/modules.order
#   CACHE_DIR/kernel.stamp (the package it came from).
# The host kernel has no CAN, so the SocketCAN tests boot this one under QEMU. The package is the
# one `apt-cache depends linux-image-amd64` names (the cloud kernel has no CAN); it is fetched with
# `apt-get download` into CACHE_DIR, only vmlinuz and the four modules are unpacked, and the .deb is
# deleted. Needs `apt-get update` to have run (scripts/install-deps does). Exit 0 when the kernel is
# there, non-zero with the reason on stderr (also kept in CACHE_DIR/fetch-error.txt for the test).
# Usage: fetch-kernel.sh CACHE_DIR
set -euo pipefail

cache=${1:?usage: fetch-kernel.sh CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
err_file=$cache/fetch-error.txt
# Dependency order: can-raw needs can; vcan needs can-dev (checked below from .modinfo).
modules=(can can-raw can-dev vcan)

fail() {
  echo "fetch-kernel: $*" | tee "$err_file" >&2
  exit 1
}

have_kernel() {
  [ -f "$cache/kernel.stamp" ] && [ -s "$cache/vmlinuz" ] || return 1
  local m
  for m in "${modules[@]}"; do [ -s "$cache/modules/$m.ko" ] || return 1; done
}

if have_kernel; then
  rm -f "$err_file"
  exit 0
fi

command -v apt-cache >/dev/null || fail "apt-cache not found (a Debian host is needed to fetch the test kernel)"
command -v dpkg-deb >/dev/null || fail "dpkg-deb not found"

pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
      sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*\)$/\1/p' | head -n1)
[ -n "$pkg" ] || fail "apt-cache depends linux-image-amd64 names no linux-image-<version> package (has apt-get update run?)"
release=${pkg#linux-image-}

tmp=$(mktemp -d "$cache/fetch.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# apt drops privileges to _apt, which cannot write into a root-owned build tree; the warning it
# prints then is harmless (the download goes ahead unsandboxed).
if ! (cd "$tmp" && apt-get download -q "$pkg" >"$tmp/apt.log" 2>&1); then
  fail "apt-get download $pkg failed: $(tail -n 3 "$tmp/apt.log" | tr '\n' ' ')"
fi
deb=$(ls "$tmp"/*.deb 2>/dev/null | head -n1)
[ -n "$deb" ] || fail "apt-get download $pkg produced no .deb"

mkdir -p "$tmp/x"
dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$tmp/x" --wildcards \
  "./boot/vmlinuz-$release" \
  "./lib/modules/$release/kernel/net/can/can.ko*" \
  "./lib/modules/$release/kernel/net/can/can-raw.ko*" \
  "./lib/modules/$release/kernel/drivers/net/can/dev/can-dev.ko*" \
  "./lib/modules/$release/kernel/drivers/net/can/vcan.ko*" ||
  fail "$pkg does not hold vmlinuz and the CAN modules (can, can-raw, can-dev, vcan)"

rm -rf "$cache/modules"
mkdir -p "$cache/modules"
for m in "${modules[@]}"; do
  f=$(find "$tmp/x/lib/modules" -name "$m.ko*" | head -n1)
  [ -n "$f" ] || fail "$pkg has no $m.ko"
  case "$f" in
    *.ko.xz) xz -dc "$f" >"$cache/modules/$m.ko" ;;
    *.ko.zst) zstd -qdc "$f" >"$cache/modules/$m.ko" ;;
    *.ko.gz) gzip -dc "$f" >"$cache/modules/$m.ko" ;;
    *) cp "$f" "$cache/modules/$m.ko" ;;
  esac
done

# Check that nothing outside the four is needed: every module's depends= must be among them and
# earlier in the load order.
loaded=" "
for m in "${modules[@]}"; do
  deps=$(objcopy -O binary -j .modinfo "$cache/modules/$m.ko" /dev/stdout 2>/dev/null |
         tr '\0' '\n' | sed -n 's/^depends=//p' | tr ',' ' ')
  for d in $deps; do
    case "$loaded" in
      *" ${d//_/-} "*|*" $d "*) ;;
      *) fail "$m.ko of $pkg needs module '$d', which the harness does not load" ;;
    esac
  done
  loaded="$loaded$m "
done

printf '%s\n' "${modules[@]}" >"$cache/modules.order"
cp "$tmp/x/boot/vmlinuz-$release" "$cache/vmlinuz"
echo "$pkg" >"$cache/kernel.stamp"
rm -f "$err_file"
echo "fetch-kernel: $pkg unpacked into $cache"
