#!/usr/bin/env bash
# The installed pilesafe, as a cell would run it (docs/operations.md): install the build into a
# DESTDIR with the prefix /usr, check the layout and that no program names the source tree,
# verify the systemd units, then run the installed pilesafed with /etc/pilesafe/pilesafed.json, the
# installed Kinect driver on its shipped simulated example and the installed arm client, unmodified,
# inside a network and mount namespace made for the test (only a loopback interface, a /dev/shm of
# its own), so that their DDS domain 0 reaches nothing else. The arm client must remove an object.
#
#   tests/install/install_test.sh BUILD_DIR SOURCE_DIR [SANITIZER]
# SANITIZER (address, thread): the build is instrumented, and its programs name their sources
# for the sanitizer's reports; the source-tree check is left out, everything else holds.
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
sanitizer=${3:-}
work=$(mktemp -d /tmp/pilesafe_install_test.XXXXXX)
trap 'rm -rf "$work"' EXIT
root="$work/root"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

DESTDIR="$root" cmake --install "$build" --prefix /usr >"$work/install.log"

for f in usr/bin/pilesafe usr/bin/pilesafed usr/bin/pilesafe-refiner usr/bin/pilesafe-support \
  usr/bin/pilesafe-decision usr/bin/pilesafe-detector usr/bin/pilesafe-driver-kinect usr/bin/pilesafe-driver-sr4000 \
  usr/bin/pilesafe-driver-fotonic usr/bin/pilesafe-driver-sick-lms200 usr/bin/pilesafe-arm-client \
  usr/share/pilesafe/dds/pilesafe_qos.xml usr/share/pilesafe/models/support_random_forest.json \
  usr/share/pilesafe/idl/pilesafe_msgs/msg/Candidates.idl usr/share/pilesafe/examples/driver_kinect_sim.json \
  usr/share/pilesafe/examples/arm_client/main.cc usr/share/doc/pilesafe/operations.md \
  usr/share/pilesafe/ros2/pilesafe_msgs/package.xml usr/share/pilesafe/ros2/pilesafe_msgs/msg/Candidates.msg \
  etc/pilesafe/pilesafed.json etc/pilesafe/driver_kinect.json etc/pilesafe/driver_sr4000.json \
  etc/pilesafe/driver_fotonic.json etc/pilesafe/driver_sick_lms200.json \
  lib/systemd/system/pilesafed.service lib/systemd/system/pilesafe-driver@.service \
  usr/lib/sysusers.d/pilesafe.conf usr/lib/tmpfiles.d/pilesafe.conf; do
  [[ -e "$root/$f" ]] || fail "$f is not installed"
done
echo "layout: every file in place"

if [[ -n "$sanitizer" ]]; then
  echo "source-tree check left out: a $sanitizer-sanitized build names its sources for its reports"
elif grep -l -F "$source" "$root"/usr/bin/* >"$work/named"; then
  fail "these programs name the source tree $source: $(cat "$work/named")"
else
  echo "no program names the source tree"
fi

# Every config in /etc/pilesafe is on one domain with one profile.
domains=$(cat "$root"/etc/pilesafe/*.json | grep -o '"domain_id": *[0-9]*' | sort -u | wc -l)
profiles=$(cat "$root"/etc/pilesafe/*.json | grep -o '"participant_profile": *"[a-z_]*"' | sort -u | wc -l)
[[ $domains == 1 && $profiles == 1 ]] || fail "the configs in /etc/pilesafe use $domains domains and $profiles profiles"
# The package's conffiles are exactly the configs installed in /etc/pilesafe.
diff <(cd "$root" && ls etc/pilesafe/* | sed 's|^|/|') "$source/deploy/debian/conffiles" ||
  fail "deploy/debian/conffiles does not list the configs installed in /etc/pilesafe"

# systemd-analyze verify: the units' syntax, their ExecStart programs under the root.
for unit in pilesafed.service pilesafe-driver@kinect.service; do
  src="$root/lib/systemd/system/${unit/@kinect/@}"
  cp "$src" "$work/$unit"
  sed -i "s|/usr/bin/|$root/usr/bin/|g; s|/etc/pilesafe|$root/etc/pilesafe|g" "$work/$unit"
  if ! systemd-analyze verify --man=no "$work/$unit" >"$work/verify.log" 2>&1; then
    cat "$work/verify.log" >&2
    fail "systemd-analyze verify $unit"
  fi
  # Messages about this machine's own units are not ours.
  if grep -v -e "^$" "$work/verify.log" | grep -F "$unit" >&2; then fail "systemd-analyze verify $unit warns"; fi
done
echo "systemd-analyze verify: both units clean"

for program in "$root"/usr/bin/*; do
  "$program" --version | grep -q "0\.[0-9]*\.[0-9]*" || fail "$program --version"
done
echo "--version: every installed program"

# The cell, from the installed files alone, in namespaces of its own.
cat >"$work/cell.sh" <<CELL
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
"$root/usr/bin/pilesafed" --config "$root/etc/pilesafe/pilesafed.json" 2>"$work/pilesafed.log" &
daemon=\$!
"$root/usr/bin/pilesafe-driver-kinect" --config "$root/usr/share/pilesafe/examples/driver_kinect_sim.json" \
  2>"$work/driver.log" &
driver=\$!
status=0
"$root/usr/bin/pilesafe-arm-client" --removals 1 --timeout 60 --grasp-s 0 >"$work/arm.log" 2>&1 || status=\$?
kill -TERM "\$driver" "\$daemon"
wait "\$driver" || true
wait "\$daemon" || status=\$?
exit \$status
CELL
if ! unshare --map-root-user --net --mount bash "$work/cell.sh"; then
  for log in arm pilesafed driver; do
    echo "--- $log.log" >&2
    tail -n 30 "$work/$log.log" >&2 || true
  done
  fail "the installed cell did not remove an object"
fi
cat "$work/arm.log"
grep -q "^removed " "$work/arm.log" || fail "the arm client removed nothing"
grep -q "stopped" "$work/pilesafed.log" || fail "pilesafed did not stop cleanly"
echo "the installed cell ran: pilesafed, the simulated Kinect driver and the arm client"
