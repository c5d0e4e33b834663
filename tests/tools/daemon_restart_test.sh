#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided stopped with SIGTERM and started again, as systemd restarts it, under clients that
# keep running: robstridectl watch and record, robstride-web (when built) and sine_client. Each
# must take the new daemon's samples (a new process, a new participant) instead of distrusting
# both or freezing on the old one's; sine_client must notice that its motor is no longer enabled
# (the stopping daemon e-stops it; a restarted daemon never enables a motor by itself) and stop. Conditions are polled; timeouts
# only end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 sine_client=$3 source_dir=$4 web=${5:-}
python=/usr/bin/python3  # Debian's, with python3-websockets
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
fail() {
  echo "FAILED: $*" >&2
  for log in daemon.out watch.json record.csv web.out web-client.out sine.out; do
    [[ -s $work/$log ]] && { echo "--- last lines of $log:" >&2; tail -n 8 "$work/$log" >&2; }
  done
  exit 1
}
source "$source_dir/tests/lib/sim_daemon.sh"
prefix="rt/restart_test_$$/"
# wait_for SECONDS DESCRIPTION COMMAND…: until COMMAND succeeds.
wait_for() {
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq 1 $((seconds * 20))); do "$@" && return 0; sleep 0.05; done
  fail "$what"
}
lines() { wc -l <"$1"; }
fresh_after() { tail -n +$(($2 + 1)) "$1" | grep -q "$3"; }

start_sim_daemon "$daemon" "$prefix"
"$ctl" --prefix "$prefix" --timeout 20 watch --json --duration 300 >"$work/watch.json" 2>&1 &
"$ctl" --prefix "$prefix" --timeout 20 record --duration 300 -o "$work/record.csv" >"$work/record.out" 2>&1 &
"$sine_client" --prefix "$prefix" --motor shoulder --duration 300 >"$work/sine.out" 2>&1 &
sine_pid=$!
if [[ -n $web ]]; then
  "$web" --listen 127.0.0.1:0 --prefix "$prefix" >"$work/web.out" 2>&1 &
  wait_for 30 "robstride-web did not say where it serves" grep -q "serving http://127.0.0.1:[0-9]*/" "$work/web.out"
  url=$(grep -o "http://127.0.0.1:[0-9]*/" "$work/web.out" | head -n 1)
  # One line per state message: stale, then each bus's sequence.
  "$python" -u - "${url/http/ws}ws" >"$work/web-client.out" 2>&1 <<'PY' &
import asyncio, json, sys
import websockets
async def main():
    async with websockets.connect(sys.argv[1]) as ws:
        await ws.send(json.dumps({"type": "subscribe", "state_hz": 20}))
        while True:
            m = json.loads(await ws.recv())
            if m["type"] == "state":
                print("stale" if m["stale"] else "fresh", *[b["sequence"] for b in m["buses"]])
asyncio.run(main())
PY
fi
wait_for 30 "watch never showed fresh state" grep -q '"stale":false' "$work/watch.json"
wait_for 30 "record wrote no row" test -s "$work/record.csv"
wait_for 30 "sine_client never drove shoulder" grep -q "position" "$work/sine.out"
[[ -z $web ]] || wait_for 30 "the gateway never sent fresh state" grep -q "^fresh" "$work/web-client.out"

kill -TERM "$pid"
wait "$pid" || fail "robstrided exited $? after SIGTERM"
# Each client has seen the daemon go before the new one comes: what follows is the new one's.
wait_for 30 "watch did not mark the stopped daemon's state stale" grep -q '"stale":true' "$work/watch.json"
[[ -z $web ]] || wait_for 30 "the gateway did not mark state stale" grep -q "^stale" "$work/web-client.out"
watch_mark=$(lines "$work/watch.json") record_mark=$(lines "$work/record.csv")
web_mark=0
[[ -z $web ]] || web_mark=$(lines "$work/web-client.out")
mv "$work/daemon.out" "$work/first-daemon.out"
start_sim_daemon "$daemon" "$prefix"

wait_for 60 "watch did not take the restarted daemon's state" fresh_after "$work/watch.json" "$watch_mark" '"stale":false'
wait_for 60 "record wrote no row of the restarted daemon" test "$(lines "$work/record.csv")" -gt "$record_mark"
[[ -z $web ]] || wait_for 60 "the gateway did not take the restarted daemon's state" \
  fresh_after "$work/web-client.out" "$web_mark" "^fresh"
# sine_client drove an enabled motor. The stopping daemon put it in estop, and the new one has it
# disabled: either way it must say so and stop.
wait_for 60 "sine_client did not stop when its motor was no longer enabled" \
  grep -Eq "shoulder is (estop|disabled), not enabled: stopping" "$work/sine.out"
status=0
wait "$sine_pid" || status=$?
((status == 1)) || fail "sine_client exited $status after the restart, not 1"
for log in watch.json record.out web.out; do
  if [[ -s $work/$log ]] && grep -q "more than one process claims to be robstrided" "$work/$log"; then
    fail "$log: the restarted daemon was taken for a second claimant: $(grep -m1 "claims" "$work/$log")"
  fi
done
echo "restart: watch, record${web:+, robstride-web} and sine_client followed the restarted daemon"
