#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstride-web against robstrided on config/sim.yaml (a topic prefix of its own):
#   api      the JSON API, message by message, and the Python example (tests/tools/web_api_test.py)
#   browser  the dashboard in headless Chromium (tests/tools/web_browser_test.py); the screenshot
#            goes to BUILD/web-dashboard.png. Without chromium it skips (exit 77) unless
#            ROBSTRIDE_REQUIRE_BROWSER=1.
# Conditions are polled; timeouts only end a failing run.
set -euo pipefail
mode=$1 daemon=$2 web=$3 ctl=$4 sine=$5 source_dir=$6 build_dir=$7
python=/usr/bin/python3  # Debian's, with python3-websockets
if [[ $mode == browser ]] && ! command -v chromium >/dev/null; then
  [[ ${ROBSTRIDE_REQUIRE_BROWSER:-0} == 1 ]] && { echo "FAILED: chromium is not installed" >&2; exit 1; }
  echo "SKIPPED: chromium is not installed (apt-get install chromium)"
  exit 77
fi
work=$(mktemp -d)
cleanup() {
  for p in ${sine_pid:-} ${estop_web_pid:-} ${wide_web_pid:-} ${web_pid:-} ${pid:-}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  echo "--- robstride-web:" >&2; cat "$work/web.out" >&2 || true
  echo "--- robstrided:" >&2; tail -n 30 "$work/daemon.out" >&2 || true
  echo "--- robstrided's lifecycle changes:" >&2; grep -e " -> " "$work/daemon.out" | tail -n 12 >&2 || true
  [[ -e $work/sine.out ]] && { echo "--- sine_client:" >&2; grep -v "^t " "$work/sine.out" | tail -n 12 >&2; }
  exit 1
}
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/web_test_$$/"

# The browser test takes state at 1 kHz (the four motors' cycles allow 1350 a second): the
# gateway decimates it to the page's rate, and the page must keep drawing.
state_rate=0
[[ $mode == browser ]] && state_rate=1000
sed "s|topic_prefix: .*|topic_prefix: $prefix\n  state_rate_hz: $state_rate|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
# The browser test jogs the elbow from the page: on a loaded machine the gateway's stream may be
# starved for longer than the default 100 ms watchdog, which would then (rightly) stop the elbow.
if [[ $mode == browser ]]; then
  sed -i 's|^        limits: {position: \[-2.5, 2.5\], velocity: 6}$|&\n        command_timeout_ms: 1000|' "$work/sim.yaml"
  grep -q "command_timeout_ms: 1000" "$work/sim.yaml" || fail "config/sim.yaml changed: the elbow's limits line was not found"
fi
"$daemon" --config "$work/sim.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] && break; sleep 0.05; done
[[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] || fail "the daemon did not configure its 4 motors"
grep -o "state at [0-9]* Hz" "$work/daemon.out" || fail "the daemon does not say its state rate"

# The token file: the service user and its group only.
head -c 24 /dev/urandom | base64 >"$work/token"
chmod 640 "$work/token"
mkdir "$work/recordings"
export ROBSTRIDE_TEST_RECORDINGS="$work/recordings"  # the API test fills it past what is listed
"$web" --listen 127.0.0.1:0 --token-file "$work/token" --prefix "$prefix" --max-clients 6 --timeout 10 \
  --recordings "$work/recordings" --recording-max-seconds 600 \
  >"$work/web.out" 2>&1 &
web_pid=$!
for _ in $(seq 1 400); do grep -q "serving http://127.0.0.1:[0-9]*/" "$work/web.out" && break; sleep 0.05; done
url=$(grep -o "http://127.0.0.1:[0-9]*/" "$work/web.out" | head -n 1)
[[ -n $url ]] || fail "robstride-web did not say where it serves"
grep -q "(loopback only); writes need the token in $work/token" "$work/web.out" ||
  fail "robstride-web's start line does not say loopback only and how writes are protected"

ctl=("$ctl" --prefix "$prefix" --timeout 20)
case $mode in
  api)
    "$python" "$source_dir/tests/tools/web_api_test.py" "$url" "$work/token" "${ctl[@]}" || fail "the JSON API test"
    out=$("$python" "$source_dir/tools/examples/web_client.py" --url "${url/http/ws}ws" status) ||
      fail "web_client.py status exited $?: $out"
    for motor in shoulder elbow wrist gripper; do
      grep -Eq "^$motor +sim_arm:[0-9] +rs-0[0-9]|^$motor +sim_arm:[0-9] +el-05" <<<"$out" ||
        fail "web_client.py status has no line for $motor: $out"
    done
    out=$("$python" "$source_dir/tools/examples/web_client.py" --url "${url/http/ws}ws" --token-file "$work/token" \
      param-set shoulder limit_spd 4.5) || fail "web_client.py param-set exited $?: $out"
    grep -q "param set shoulder: ok: limit_spd (0x7017) = 4.5, read back" <<<"$out" || fail "web_client.py param-set: $out"
    [[ $("${ctl[@]}" param get shoulder limit_spd) == *"= 4.5"* ]] || fail "robstridectl does not read the 4.5 written"
    status=0
    "$python" "$source_dir/tools/examples/web_client.py" --url "${url/http/ws}ws" enable shoulder >"$work/noauth" 2>&1 ||
      status=$?
    [[ $status -eq 1 ]] && grep -q "writes need the token" "$work/noauth" ||
      fail "web_client.py enable without the token exited $status: $(cat "$work/noauth")"
    # --estop-needs-token: a site that wants the e-stop behind the token gets it there.
    "$web" --listen 127.0.0.1:0 --token-file "$work/token" --prefix "$prefix" --estop-needs-token \
      >"$work/web-estop.out" 2>&1 &
    estop_web_pid=$!
    for _ in $(seq 1 400); do grep -q "serving http://127.0.0.1:[0-9]*/" "$work/web-estop.out" && break; sleep 0.05; done
    estop_url=$(grep -o "http://127.0.0.1:[0-9]*/" "$work/web-estop.out" | head -n 1)
    [[ -n $estop_url ]] || fail "robstride-web --estop-needs-token did not start: $(cat "$work/web-estop.out")"
    status=0
    "$python" "$source_dir/tools/examples/web_client.py" --url "${estop_url/http/ws}ws" estop >"$work/estop-noauth" 2>&1 ||
      status=$?
    [[ $status -eq 1 ]] && grep -q "writes need the token" "$work/estop-noauth" ||
      fail "an e-stop without the token on --estop-needs-token exited $status: $(cat "$work/estop-noauth")"
    # Token guessing by reconnecting: five wrong tokens are weighed, then the address waits, and even
    # the right token is not tried until the wait is over.
    "$python" - "${estop_url/http/ws}ws" "$work/token" <<'PY' || fail "wrong tokens by reconnecting were not held back"
import asyncio
import json
import sys
import time

import websockets

url, token = sys.argv[1], open(sys.argv[2], encoding="utf-8").read().strip()


async def auth(secret):
    async with websockets.connect(url) as ws:
        await ws.send(json.dumps({"type": "auth", "token": secret}))
        while True:
            message = json.loads(await ws.recv())
            if message["type"] == "auth":
                return message


async def main():
    reasons = [(await auth(f"guess-{i:030d}")).get("reason", "") for i in range(7)]
    if reasons[:6] != ["wrong token"] * 6 or not reasons[6].startswith("too many wrong tokens"):
        sys.exit(f"FAILED: seven guesses, each on a new connection, were answered {reasons}")
    held = await auth(token)
    if held["ok"] or "was not tried" not in held.get("reason", ""):
        sys.exit(f"FAILED: the right token right after the guesses: {held}")
    deadline = time.monotonic() + 30
    while not (answer := await auth(token))["ok"]:
        if time.monotonic() > deadline:
            sys.exit(f"FAILED: the right token never got through after the wait: {answer}")
        await asyncio.sleep(0.2)


asyncio.run(main())
PY
    grep -q "a wrong token from 127.0.0.1; its next is weighed in 1 s" "$work/web-estop.out" ||
      fail "the gateway did not log the held-back wrong tokens: $(cat "$work/web-estop.out")"
    kill "$estop_web_pid"
    # Beyond loopback only this machine's names and --allow-origin pass Host, and a WebSocket's
    # Origin must be the page it came by: a page of another site resolving here (DNS rebinding)
    # gets 403.
    "$web" --listen 0.0.0.0:0 --prefix "$prefix" --allow-origin robot.example >"$work/web-wide.out" 2>&1 &
    wide_web_pid=$!
    for _ in $(seq 1 400); do grep -q "serving http://0.0.0.0:[0-9]*/" "$work/web-wide.out" && break; sleep 0.05; done
    wide_port=$(grep -o "http://0.0.0.0:[0-9]*/" "$work/web-wide.out" | head -n 1 | grep -o "[0-9]*/$" | tr -d /)
    [[ -n $wide_port ]] || fail "robstride-web on 0.0.0.0 did not start: $(cat "$work/web-wide.out")"
    "$python" - "$wide_port" "$(hostname)" <<'PY' || fail "the Host and Origin allow-list beyond loopback"
import http.client
import sys

port, hostname = sys.argv[1], sys.argv[2]
failed = False


def status(host, origin=None, websocket=False):
    connection = http.client.HTTPConnection("127.0.0.1", int(port), timeout=20)
    headers = {"Host": host}
    if websocket:
        headers.update({"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version": "13",
                        "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="})
    if origin:
        headers["Origin"] = origin
    connection.request("GET", "/ws" if websocket else "/", headers=headers)
    answer = connection.getresponse().status
    connection.close()
    return answer


for host, origin, websocket, expected in (
        (f"evil.example:{port}", None, False, 403),
        (f"evil.example:{port}", f"http://evil.example:{port}", True, 403),
        (f"127.0.0.1:{port}", "http://evil.example", True, 403),
        (f"robot.example:{port}", None, False, 200),
        (f"{hostname}:{port}", None, False, 200),
        (f"127.0.0.1:{port}", None, False, 200),
        (f"robot.example:{port}", f"http://robot.example:{port}", True, 101)):
    got = status(host, origin, websocket)
    if got != expected:
        failed = True
        print(f"FAILED: Host {host}, Origin {origin}, WebSocket {websocket}: {got}, not {expected}", file=sys.stderr)
sys.exit(1 if failed else 0)
PY
    kill "$wide_web_pid"
    ;;
  browser)
    # sine_client stops, rightly, once the shoulder leaves enabled. On a starved host the simulated
    # shoulder can miss replies for long enough to go offline, or reach its own canTimeout: it is
    # then started again (enabling the shoulder again), and sine.out says why it stopped.
    drive_shoulder() {
      trap 'kill "$child" 2>/dev/null; exit 0' TERM
      while :; do
        "$sine" --prefix "$prefix" --motor shoulder --amplitude 0.8 --frequency 0.5 --duration 600 &
        child=$!
        status=0
        wait "$child" || status=$?
        echo "sine_client exited $status; started again"
        sleep 0.5  # a backoff, should it fail at once
      done
    }
    drive_shoulder >"$work/sine.out" 2>&1 &
    sine_pid=$!
    expected=$("${ctl[@]}" param get shoulder loc_kp --json) || fail "robstridectl param get exited $?"
    "$python" "$source_dir/tests/tools/web_browser_test.py" "$url" "$build_dir/web-dashboard.png" "$expected" \
      "$work/token" "$pid" ||
      fail "the dashboard in Chromium"
    grep -e "sine_client" "$work/sine.out" || true  # what stopped it, if anything did
    ;;
  *)
    echo "usage: $0 api|browser ..." >&2
    exit 2
    ;;
esac
echo "robstride-web $mode test passed"
