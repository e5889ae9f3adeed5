#!/usr/bin/env bash
# `pilesafe record` on a full disk (docs/testing.md, "Faults"): in network and mount namespaces
# made for the test, the simulated Kinect driver publishes 4.9 MB clouds and `pilesafe record`
# writes them to a 12 MiB tmpfs. It must stop with exit code 1, naming the file and the full
# disk, and leave a capture that reads whole (strictly, without --salvage) with every sample
# written before.
#
#   record_full_disk_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)" source="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$work/config.json" << JSON
{"dds": {"domain_id": 93, "participant_profile": "pilesafe_loopback"}, "log_level": "warn"}
JSON
sed -e 's/"domain_id": 0, "participant_profile": "pilesafe_cell"/"domain_id": 93, "participant_profile": "pilesafe_loopback"/' \
  -e "s|\"cartons.json\"|\"$source/deploy/examples/cartons.json\"|" -e 's/"rate_hz": 1.0/"rate_hz": 5.0/' \
  "$source/deploy/examples/driver_kinect_sim.json" > "$work/driver.json"

cat > "$work/run.sh" << RUN
set -uo pipefail
mount -t tmpfs tmpfs /dev/shm
mkdir -p "$work/disk"
mount -t tmpfs -o size=12m tmpfs "$work/disk"
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
"$build/drivers/pilesafe-driver-kinect" --config "$work/driver.json" 2> "$work/driver.log" &
driver=\$!
"$build/tools/pilesafe/pilesafe" record --config "$work/config.json" --seconds 60 -o "$work/disk/cloud.cap" \
  rt/pilesafe/kinect/points > "$work/record.out" 2> "$work/record.err"
echo \$? > "$work/record.status"
"$build/tools/pilesafe/pilesafe" capture info --json "$work/disk/cloud.cap" > "$work/info.json" 2> "$work/info.err"
echo \$? > "$work/info.status"
kill -TERM "\$driver"
wait "\$driver"
RUN
unshare --map-root-user --net --mount bash "$work/run.sh" || fail "the namespaces could not be made"
cat "$work/record.err" "$work/record.out"
[[ "$(cat "$work/record.status")" == 1 ]] || fail "pilesafe record exited with $(cat "$work/record.status"), not 1"
grep -q "cloud.cap: cannot write the capture after [0-9]* samples: No space left on device" "$work/record.err" ||
  fail "pilesafe record did not name the file and the full disk"
[[ "$(cat "$work/info.status")" == 0 ]] || { cat "$work/info.err" >&2; fail "the capture does not read whole"; }
written="$(sed -nE 's/.*cannot write the capture after ([0-9]+) samples.*/\1/p' "$work/record.err")"
grep -q "\"samples\": $written" "$work/info.json" || { cat "$work/info.json" >&2; fail "the capture does not hold the $written samples written"; }
((written >= 1)) || fail "no sample was written before the disk was full"
echo "pilesafe record on a full disk: exit 1 naming it, and a capture of $written samples that reads whole"
