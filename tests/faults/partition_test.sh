#!/usr/bin/env bash
# A network partition between two hosts (docs/testing.md, "Faults"). Two network namespaces made
# for the test, each with its own mounts, are joined by a veth pair (192.168.77.1 and .2, which
# exist only inside them), over the pilesafe_cell_udp profile:
#   the cell host:   pilesafed, and `pilesafe watch`, an arm beside it;
#   the sensor host: `pilesafe publish`, a detector sending a detection every 0.5 s, and
#                    `pilesafe watch`, an arm on the far side of the link.
# Once the cell ranks, the link is cut for 25 s (longer than the 20 s participant lease, so the
# hosts forget each other and must find each other again), then restored. What must hold:
#   - the cell-side arm: the ranking in force is withdrawn ("aged out") within 1 s of its scan
#     being decision.max_age_s (3 s) old; no ranking of a scan older than that ever arrives;
#     nothing is ranked while the link is down; ranking resumes within 20 s of the link's return;
#   - the far-side arm: the decision service's liveliness is lost within 5 s of the cut; it is
#     back, with a ranking, within 20 s of the link's return.
#
#   partition_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)" source="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$work/config.json" << JSON
{"dds": {"domain_id": 92, "qos_file": "$build/share/pilesafe/dds/pilesafe_qos.xml",
         "participant_profile": "pilesafe_cell_udp"},
 "health_period_s": 0.5, "log_level": "info", "decision": {"max_age_s": 3.0}}
JSON
pilesafe="$build/tools/pilesafe/pilesafe"

# The sensor host: waits for its end of the link, then publishes and watches until told to stop.
cat > "$work/sensor.sh" << SENSOR
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
until ip link show s0 > /dev/null 2>&1; do sleep 0.05; done
ip addr add 192.168.77.2/24 dev s0
ip link set s0 up
until ip -o link show s0 | grep -q LOWER_UP; do sleep 0.05; done
ip route add 224.0.0.0/4 dev s0
"$pilesafe" watch --json --config "$work/config.json" > "$work/far.jsonl" 2> "$work/far.err" &
watch=\$!
"$pilesafe" publish "$source/tests/data/stack_of_three.json" --rate 2 --config "$work/config.json" \
  2> "$work/publish.err" &
publish=\$!
until [[ -e "$work/stop" ]]; do sleep 0.1; done
kill -INT "\$publish" "\$watch"
wait "\$publish" "\$watch"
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
ip addr add 192.168.77.1/24 dev c0
ip link set c0 up
# Until the link has carrier: Fast DDS announces only the running interfaces' addresses, so a
# participant started before would be reachable on 127.0.0.1 alone (docs/operations.md).
until ip -o link show c0 | grep -q LOWER_UP; do sleep 0.05; done
ip route add 224.0.0.0/4 dev c0
"$build/services/pilesafed" --config "$work/config.json" 2> "$work/pilesafed.log" &
pilesafed=\$!
"$pilesafe" watch --json --config "$work/config.json" > "$work/cell.jsonl" 2> "$work/cell.err" &
watch=\$!
ranked() { grep -q '"status":"OK"' "\$1" 2> /dev/null; }
for _ in \$(seq 300); do ranked "$work/cell.jsonl" && ranked "$work/far.jsonl" && break; sleep 0.1; done
date +%s.%N > "$work/cut"
ip link set c0 down
sleep 25
ip link set c0 up
date +%s.%N > "$work/restored"
sleep 20
touch "$work/stop"
wait "\$sensor"
kill -INT "\$watch" "\$pilesafed"
wait "\$watch" "\$pilesafed"
CELL

unshare --map-root-user --net --mount bash "$work/cell.sh" || {
  cat "$work"/*.err "$work/pilesafed.log" >&2 || true
  fail "the namespaces could not be made, or a process failed"
}

python3 - "$work" << 'PY' || { cat "$work/pilesafed.log" >&2; exit 1; }
import json, pathlib, sys
work = pathlib.Path(sys.argv[1])
cut = float((work / "cut").read_text())
restored = float((work / "restored").read_text())
max_age = 3.0
failures = []

def events(name):
    return [json.loads(line) for line in (work / name).read_text().splitlines() if line.strip()]

def ranked(e):
    return e["event"] == "candidates" and e["status"] in ("OK", "NO_SAFE_OBJECT")

def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        failures.append(what)

cell, far = events("cell.jsonl"), events("far.jsonl")
check(any(ranked(e) and e["time_s"] < cut for e in cell), "the cell-side arm had a ranking before the cut")
aged = [e for e in cell if e["event"] == "candidates" and e["time_s"] > cut and "aged out" in e["reason"]]
check(bool(aged), "the cell-side arm saw the ranking withdrawn after the cut")
if aged:
    check(aged[0]["scan_age_s"] <= max_age + 1.0,
          f"withdrawn when its scan was {aged[0]['scan_age_s']:.2f} s old (at most {max_age} + 1 s)")
old = [e for e in cell + far if ranked(e) and e["scan_age_s"] > max_age]
check(not old, f"no ranking of a scan older than {max_age} s arrived ({len(old)} did)")
during = [e for e in cell if ranked(e) and cut + max_age + 1.0 < e["time_s"] < restored]
check(not during, f"nothing ranked while the link was down ({len(during)} were)")
check(any(ranked(e) and restored < e["time_s"] < restored + 20 for e in cell),
      "the cell-side arm had a ranking within 20 s of the link's return")
lost = [e for e in far if e["event"] == "liveliness" and e["alive_writers"] == 0 and e["time_s"] > cut]
check(bool(lost) and lost[0]["time_s"] - cut <= 5.0,
      "the far-side arm lost the decision service's liveliness within 5 s of the cut"
      + (f" ({lost[0]['time_s'] - cut:.2f} s)" if lost else ""))
back = [e for e in far if e["event"] == "liveliness" and e["alive_writers"] > 0 and e["time_s"] > restored]
check(bool(back) and back[0]["time_s"] - restored <= 20.0,
      "the far-side arm had the decision service back within 20 s of the link's return"
      + (f" ({back[0]['time_s'] - restored:.2f} s)" if back else ""))
check(any(ranked(e) and restored < e["time_s"] < restored + 20 for e in far),
      "the far-side arm had a ranking within 20 s of the link's return")
sys.exit(1 if failures else 0)
PY
echo "a 25 s partition between two hosts: the ranking aged out in time on the cell, the far arm lost the decision service, both recovered"
