#!/usr/bin/env bash
# The Debian package on a fresh Debian 12 root (docs/operations.md): debootstrap a minimal
# bookworm, install the .deb into it with apt (its declared dependencies only), then run the
# cell from it: pilesafed with /etc/pilesafe/pilesafed.json, the Kinect driver's shipped
# simulated example and the example arm client, in a network namespace of their own. Reports the
# package's size, the install time and what the arm did. As root; needs debootstrap and a Debian
# mirror; not part of CI (it downloads about 100 MB and takes minutes).
#
#   tools/package_smoke.sh [DEB] [MIRROR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deb=$(realpath "${1:-$(ls build/release/pilesafe_*_amd64.deb | tail -n 1)}")
mirror=${2:-http://deb.debian.org/debian}
root=$(mktemp -d /tmp/pilesafe_debian12.XXXXXX)
cleanup() {
  umount -R "$root/proc" "$root/dev" 2>/dev/null || true
  rm -rf "$root"
}
trap cleanup EXIT
log() { printf '[package_smoke] %s\n' "$*" >&2; }

log "package: $deb ($(du -h "$deb" | cut -f1), installed size $(dpkg-deb -f "$deb" Installed-Size) KiB)"
log "Depends: $(dpkg-deb -f "$deb" Depends)"
start=$(date +%s)
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.debootstrap.log" 2>&1 ||
  { tail -n 20 "$root.debootstrap.log" >&2; exit 1; }
log "debootstrap: $(($(date +%s) - start)) s"
mount --bind /proc "$root/proc"
mount --rbind /dev "$root/dev"
cp "$deb" "$root/tmp/pilesafe.deb"
start=$(date +%s)
chroot "$root" apt-get update -qq
DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get install -y -qq --no-install-recommends /tmp/pilesafe.deb \
  >"$root.install.log" 2>&1 || { tail -n 30 "$root.install.log" >&2; exit 1; }
log "apt-get install of the package and its dependencies: $(($(date +%s) - start)) s"
chroot "$root" id pilesafe
chroot "$root" stat -c '%U:%G %a %n' /var/lib/pilesafe
chroot "$root" pilesafed --version

cat >"$root/tmp/cell.sh" <<'CELL'
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up 2>/dev/null || true
pilesafed --config /etc/pilesafe/pilesafed.json 2>/tmp/pilesafed.log &
daemon=$!
pilesafe-driver-kinect --config /usr/share/pilesafe/examples/driver_kinect_sim.json 2>/tmp/driver.log &
driver=$!
status=0
pilesafe-arm-client --removals 1 --timeout 60 --grasp-s 0 || status=$?
kill -TERM "$driver" "$daemon"
wait "$driver" "$daemon" || true
exit $status
CELL
# ip comes from the host: the namespace is made before the chroot.
unshare --net --mount sh -c "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && \
  chroot '$root' bash /tmp/cell.sh" || { tail -n 20 "$root/tmp/pilesafed.log" >&2; exit 1; }
log "the cell ran from the package on a fresh Debian 12 root"
