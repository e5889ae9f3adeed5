#!/usr/bin/env bash
# The cell on two hosts that find each other through a Fast DDS Discovery Server (docs/testing.md,
# "Faults"; docs/operations.md, "Two hosts"). Two network namespaces made for the test, each with
# its own mounts, are joined by a veth pair (192.168.78.1 and .2, which exist only inside them),
# over the pilesafe_cell_udp profile. Neither namespace routes multicast, so the hosts can only
# find each other through the server (fast-discovery-server on the cell host, on the link's
# address; every process a client through ROS_DISCOVERY_SERVER).
#   one host:   pilesafed, `pilesafe publish` (a detection every 0.25 s) and `pilesafe watch`
#               (an arm), all on the cell host, for 12 s;
#   two hosts:  publish and watch on the sensor host instead, for 12 s.
# What must hold: both arms are ranked, no ranking is older than decision.max_age_s, and the
# far arm's ranking arrives within max_age. Each arm's latency (scan stamp to candidates at the
# arm, its own clock: scan_age_s) is reported, p50 and p99.
#
#   two_hosts_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)" source="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v fast-discovery-server > /dev/null || fail "fast-discovery-server is not installed (Debian: fastdds-tools)"

cat > "$work/config.json" << JSON
{"dds": {"domain_id": 98, "qos_file": "$build/share/pilesafe/dds/pilesafe_qos.xml",
         "participant_profile": "pilesafe_cell_udp"},
 "health_period_s": 0.5, "log_level": "info", "decision": {"max_age_s": 3.0}}
JSON
pilesafe="$build/tools/pilesafe/pilesafe"
scene="$source/tests/data/stack_of_three.json"

# An arm and a detector on one host for 12 s: `watch` JSON lines into $1.jsonl.
cat > "$work/arm_and_detector.sh" << ARM
set -euo pipefail
"$pilesafe" watch --json --config "$work/config.json" > "$work/\$1.jsonl" 2> "$work/\$1.watch.err" &
watch=\$!
"$pilesafe" publish "$scene" --rate 4 --seconds 12 --config "$work/config.json" 2> "$work/\$1.publish.err"
kill -INT "\$watch"
wait "\$watch"
ARM

# The sensor host: waits for its end of the link, then runs the arm and the detector.
cat > "$work/sensor.sh" << SENSOR
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
until ip link show s0 > /dev/null 2>&1; do sleep 0.05; done
ip addr add 192.168.78.2/24 dev s0
ip link set s0 up
until ip -o link show s0 | grep -q LOWER_UP; do sleep 0.05; done
until [[ -e "$work/go" ]]; do sleep 0.1; done
ROS_DISCOVERY_SERVER=192.168.78.1:11811 bash "$work/arm_and_detector.sh" two_hosts
SENSOR

# The cell host: this namespace.
cat > "$work/cell.sh" << CELL
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
unshare --net --mount bash "$work/sensor.sh" &
sensor=\$!
# Until unshare has made the sensor host's namespace: a veth end moved before would stay here.
until [[ "\$(readlink /proc/\$sensor/ns/net)" != "\$(readlink /proc/self/ns/net)" ]]; do sleep 0.05; done
ip link add c0 type veth peer name s0 netns "\$sensor"
ip addr add 192.168.78.1/24 dev c0
ip link set c0 up
# Until the link has carrier: Fast DDS announces only the running interfaces' addresses, so a
# participant started before would be reachable on 127.0.0.1 alone (docs/operations.md).
until ip -o link show c0 | grep -q LOWER_UP; do sleep 0.05; done
# On the link's address: with the default (any address) the server sometimes cannot open its port.
fast-discovery-server -i 0 -l 192.168.78.1 -p 11811 > "$work/server.log" 2>&1 &
server=\$!
for _ in \$(seq 100); do grep -q "Server is running" "$work/server.log" && break; sleep 0.05; done
grep -q "Server is running" "$work/server.log"
export ROS_DISCOVERY_SERVER=192.168.78.1:11811
"$build/services/pilesafed" --config "$work/config.json" 2> "$work/pilesafed.log" &
pilesafed=\$!
bash "$work/arm_and_detector.sh" one_host
touch "$work/go"
wait "\$sensor"
kill -INT "\$pilesafed"
wait "\$pilesafed"
kill "\$server"
wait "\$server" || true
CELL

unshare --map-root-user --net --mount bash "$work/cell.sh" || {
  cat "$work"/*.err "$work/pilesafed.log" "$work/server.log" >&2 || true
  fail "the namespaces could not be made, or a process failed"
}

python3 - "$work" << 'PY' || { cat "$work/pilesafed.log" "$work/server.log" >&2; exit 1; }
import json, pathlib, sys
work = pathlib.Path(sys.argv[1])
max_age = 3.0
failures = []

def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        failures.append(what)

def rankings(name):
    events = [json.loads(l) for l in (work / f"{name}.jsonl").read_text().splitlines() if l.strip()]
    return [e for e in events if e["event"] == "candidates" and e["status"] in ("OK", "NO_SAFE_OBJECT")]

def percentile(values, p):  # nearest rank, as core/metrics
    ordered = sorted(values)
    return ordered[max(0, -(-len(ordered) * p // 100) - 1)]

for name in ("one_host", "two_hosts"):
    ranked = rankings(name)
    check(len(ranked) >= 10, f"{name}: the arm was ranked ({len(ranked)} rankings)")
    if not ranked:
        continue
    ages = [e["scan_age_s"] for e in ranked]
    check(max(ages) <= max_age, f"{name}: no ranking older than {max_age} s (oldest {max(ages):.3f} s)")
    print(f"latency {name}: p50 {percentile(ages, 50) * 1000:.0f} ms, p99 {percentile(ages, 99) * 1000:.0f} ms"
          f" over {len(ages)} rankings")
sys.exit(1 if failures else 0)
PY
echo "the cell on two hosts through a Discovery Server: both arms ranked within the max age"
