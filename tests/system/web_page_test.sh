#!/usr/bin/env bash
# pilesafe web in headless Chromium (docs/operations.md, "The web page"). In a network namespace
# of its own: pilesafed, `pilesafe publish` (the stack of three, 2 Hz) and `pilesafe web` on
# 127.0.0.1:8080; tests/node/web_page.cjs opens the page. What must hold: the page says to
# remove "top", ranks the three boxes top first, names no unexplained object, lists the services'
# health, and has drawn the pile, after hostile requests (a wrong method, a path outside, binary
# junk, a 40 kB path, a request never finished) were refused and the server went on. The
# screenshot is kept in BUILD_DIR/web_page.png.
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
# Hostile requests first: each is answered or dropped, and the server goes on to serve the page.
python3 - > "$work/hostile.txt" 2> "$work/hostile.err" << 'PY' || status=\$?
import socket, time
def ask(data, wait=3.0):
    for _ in range(50):
        try:
            s = socket.create_connection(("127.0.0.1", 8080), timeout=wait)
            break
        except OSError:
            time.sleep(0.1)
    s.sendall(data)
    try:
        return s.recv(200).split(b"\r\n")[0].decode()
    except (socket.timeout, ConnectionResetError):
        return "no answer"
    finally:
        s.close()
print(ask(b"DELETE / HTTP/1.1\r\n\r\n"))
print(ask(b"GET /../../etc/passwd HTTP/1.1\r\n\r\n"))
print(ask(b"\x00\xff garbage \r\n\r\n"))
print(ask(b"GET /" + b"A" * 40000 + b" HTTP/1.1\r\n\r\n"))
print(ask(b"GET / HTTP/1.1\r\n"))  # never finished: the server gives up after 2 s
PY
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

python3 - "$work/shown.json" "$work/hostile.txt" << 'PY'
import json, sys
shown = json.loads(open(sys.argv[1]).read())
hostile = open(sys.argv[2]).read().splitlines()
failures = []
def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        failures.append(what)
check(hostile[:3] == ["HTTP/1.1 405 Method Not Allowed", "HTTP/1.1 404 Not Found", "HTTP/1.1 405 Method Not Allowed"],
      f"hostile requests are refused ({hostile[:3]})")
check(len(hostile) == 5, f"every hostile request was answered or dropped ({hostile[3:]})")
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
