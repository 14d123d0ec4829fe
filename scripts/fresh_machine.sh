#!/usr/bin/env bash
# Times one of the README's set-up commands on a fresh Debian 12: a minimal bookworm root made
# by debootstrap (nothing but Debian's required packages, git and ca-certificates), entered
# with chroot, where scripts/build_time.sh runs the command from a clone of HEAD. The apt
# installs of the bootstrap are then part of the time, as on a new machine. The root is
# unmounted and removed at the end, also on failure or a signal.
#
# usage: sudo scripts/fresh_machine.sh first|second OUT.json
#   needs root, debootstrap (apt-get install -y debootstrap) and Debian's archive on the network.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
which="${1-}"
out="${2-}"
case "$which" in first|second) ;; *) echo "usage: scripts/fresh_machine.sh first|second OUT.json" >&2; exit 2 ;; esac
[ -n "$out" ] || { echo "usage: scripts/fresh_machine.sh first|second OUT.json" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "fresh_machine.sh: needs root (debootstrap, chroot, mount)" >&2; exit 2; }
command -v debootstrap >/dev/null || { echo "fresh_machine.sh: apt-get install -y debootstrap" >&2; exit 2; }
out_dir="$(cd "$(dirname "$out")" 2>/dev/null && pwd)" ||
  { echo "$(basename "$0"): the folder of $out does not exist" >&2; exit 2; }
out="$out_dir/$(basename "$out")"
[ ! -d "$out" ] || { echo "$(basename "$0"): $out is a folder; give a file name" >&2; exit 2; }

work="$(mktemp -d /var/tmp/usvbench_fresh.XXXXXX)"
sys="$work/root"
cleanup() {
  for m in dev proc; do
    if mountpoint -q "$sys/$m" 2>/dev/null; then umount "$sys/$m" || umount -l "$sys/$m"; fi
  done
  rm -rf --one-file-system "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "fresh_machine.sh: debootstrap bookworm (minbase) into $sys"
debootstrap --variant=minbase --include=git,ca-certificates bookworm "$sys" http://deb.debian.org/debian \
  > "$work/debootstrap.log" 2>&1 || { tail -20 "$work/debootstrap.log" >&2; exit 1; }
mount -t proc proc "$sys/proc"
mount --bind /dev "$sys/dev"
cp /etc/resolv.conf "$sys/etc/resolv.conf"
git clone -q "$root" "$sys/root/usvbench"
echo "fresh_machine.sh: running the $which command in the fresh root"
chroot "$sys" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  bash /root/usvbench/scripts/build_time.sh "$which" /root/result.json
cp "$sys/root/result.json" "$out"
echo "fresh_machine.sh: wrote $out"
