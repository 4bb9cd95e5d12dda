#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Puts a minimal Debian 12 root for the systemd-nspawn test into CACHE_DIR (once per build tree):
#   CACHE_DIR/root         the root file system (debootstrap --variant=minbase)
#   CACHE_DIR/root.stamp   the packages it was made with, one a line
# The packages are systemd, systemd-sysv, dbus and every Debian package that holds a shared library
# the given ELF files need (ldd, then dpkg -S), so a new library dependency of torsiond rebuilds the
# root on the next build. The archive is the one apt is configured with (apt-get indextargets reads
# /etc/apt/sources.list and sources.list.d), nothing else. Run at build time: ctest may run in an
# empty network namespace. Exit 0 when the root is there, non-zero with the reason on stderr, also
# kept in CACHE_DIR/rootfs-error.txt, which the test reports as its reason to skip.
# Usage: make-rootfs.sh CACHE_DIR ELF...
set -euo pipefail
shopt -s inherit_errexit

cache=${1:?usage: make-rootfs.sh CACHE_DIR ELF...}
shift
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
err_file=$cache/rootfs-error.txt
suite=bookworm  # Debian 12

fail() {
  echo "make-rootfs: $*" | tee "$err_file" >&2
  exit 1
}

# Every shared library the ELF files load, by its real path.
libraries() {
  local elf
  for elf in "$@"; do
    [ -f "$elf" ] || fail "$elf does not exist (is it built?)"
    ldd "$elf" | sed -n 's/^.* => \(\/[^ ]*\) .*$/\1/p' | xargs -r readlink -f
  done | sort -u
}

# systemd, dbus and the packages that own the libraries: one dpkg -S for all (it reads the whole
# database each time). dpkg knows a merged-/usr library by either of its paths, so both are asked.
needed_packages() {
  local libs lib owners
  libs=$(libraries "$@")
  owners=$(for lib in $libs; do echo "$lib"; case "$lib" in /usr/lib/*) echo "${lib#/usr}" ;; /lib/*) echo "/usr$lib" ;; esac; done |
           xargs -r dpkg -S 2>/dev/null || true)
  for lib in $libs; do
    awk -v a="$lib" -v b="/usr${lib#/usr}" -v c="${lib#/usr}" '$NF == a || $NF == b || $NF == c { f = 1 } END { exit !f }' \
        <<<"$owners" || fail "$lib (needed by one of $*) belongs to no Debian package"
  done
  printf '%s\n' systemd systemd-sysv dbus
  sed -n 's/^\([^:]*\)\(:[^:]*\)\?: .*$/\1/p' <<<"$owners" | tr ',' '\n' | sed 's/^ *//'
}

command -v dpkg >/dev/null || fail "dpkg not found (a Debian host is needed)"
packages=$(needed_packages "$@" | sort -u)

# The root is complete when its init exists (path inside the root, relative to it).
init_in_root=usr/lib/systemd/systemd
root=$cache/root
if [ -x "$root/$init_in_root" ] && [ -f "$cache/root.stamp" ] &&
   [ -z "$(comm -23 <(echo "$packages") <(sort -u "$cache/root.stamp"))" ]; then
  rm -f "$err_file"
  exit 0
fi

[ "$(id -u)" -eq 0 ] || fail "not root: debootstrap needs root (the test needs it as well)"
command -v debootstrap >/dev/null || fail "debootstrap not found (scripts/install-deps installs it)"
mirror=$(apt-get indextargets --format '$(REPO_URI) $(RELEASE)' 'Created-By: Packages' 2>/dev/null |
         awk -v s="$suite" '$2 == s { print $1; exit }')
[ -n "$mirror" ] || fail "apt has no $suite archive configured (/etc/apt/sources.list, sources.list.d)"

echo "make-rootfs: debootstrap $suite from $mirror with $(echo "$packages" | paste -sd' ')"
rm -rf "$cache/root" "$cache/root.stamp" "$cache/root.tmp"
if ! debootstrap --variant=minbase --include="$(echo "$packages" | paste -sd,)" \
       "$suite" "$cache/root.tmp" "$mirror" >"$cache/debootstrap.log" 2>&1; then
  fail "debootstrap $suite $mirror failed: $(tail -n 3 "$cache/debootstrap.log" | tr '\n' ' ')"
fi
# Nothing from the host leaks in: the container gets its own machine id at first boot.
: >"$cache/root.tmp/etc/machine-id"
mv "$cache/root.tmp" "$root"
echo "$packages" >"$cache/root.stamp"
rm -f "$err_file"
echo "make-rootfs: Debian $suite root in $cache/root"
