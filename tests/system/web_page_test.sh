#!/usr/bin/env bash
# pilesafe web in headless Chromium (docs/operations.md, "The web page"). In a network namespace
# of its own: pilesafed, `pilesafe publish` (the stack of three, 2 Hz) and `pilesafe web` on
# 127.0.0.1:8080; tests/node/web_page.cjs opens the page. What must hold: the page says to
# remove "top", ranks the three boxes top first, names no unexplained object, lists the services'
# health, and has drawn the pile. The screenshot is kept in BUILD_DIR/web_page.png.
#
#   web_page_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)" source="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v chromium > /dev/null || fail "chromium is not installed (cmake/setup.sh test installs it)"

cat > "$work/config.json" << JSON
{"dds": {"domain_id": 99, "qos_file": "$build/share/pilesafe/dds/pilesafe_qos.xml",
         "participant_profile": "pilesafe_loopback_udp"},
 "health_period_s": 0.5, "log_level": "info"}
JSON
pilesafe="$build/tools/pilesafe/pilesafe"

cat > "$work/run.sh" << RUN
set -euo pipefail
mount -t tmpfs tmpfs /dev/shm
ip link set lo up
export HOME="$work"
"$build/services/pilesafed" --config "$work/config.json" 2> "$work/pilesafed.log" &
pilesafed=\$!
"$pilesafe" web --config "$work/config.json" --port 8080 2> "$work/web.log" &
web=\$!
"$pilesafe" publish "$source/tests/data/stack_of_three.json" --rate 2 --config "$work/config.json" \
  2> "$work/publish.err" &
publish=\$!
status=0
node "$source/tests/node/web_page.cjs" http://127.0.0.1:8080/ "$build/web_page.png" > "$work/shown.json" \
  2> "$work/browser.err" || status=\$?
kill -INT "\$publish" "\$web" "\$pilesafed"
wait "\$publish" "\$web" "\$pilesafed"
exit \$status
RUN

unshare --map-root-user --net --mount bash "$work/run.sh" || {
  cat "$work"/*.err "$work/web.log" "$work/pilesafed.log" >&2 || true
  fail "the page was not shown, or a process failed"
}

python3 - "$work/shown.json" << 'PY'
import json, sys
shown = json.loads(open(sys.argv[1]).read())
failures = []
def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        failures.append(what)
check(shown["status"].startswith("OK: remove top"), f"the status says to remove top ({shown['status']!r})")
ids = [row[1] for row in shown["ranking"]]
check(ids == ["top", "middle", "bottom"], f"the ranking is top first ({ids})")
check(shown["ranking"][0][3] == "1.00" if shown["ranking"] else False, "top's p_safe is 1.00")
check(shown["unexplained"] == "none", f"no unexplained object ({shown['unexplained']!r})")
services = {row[0] for row in shown["health"]}
check({"refiner", "support", "decision"} <= services, f"the services' health is listed ({sorted(services)})")
check(shown["drawn_pixels"] > 5000, f"the pile is drawn ({shown['drawn_pixels']} pixels)")
sys.exit(1 if failures else 0)
PY
echo "the web page shows the decision, the ranking, the health and the pile"
