#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Processes dying on vcan0, with candump as the witness:
#  1. robstrided SIGKILLed while two motors run: no frame from any host after
#     it died, and each robstride-sim motor drops to reset by its own
#     canTimeout (seen in its active reports).
#  2. robstride-sim SIGKILLed and restarted under a running robstrided: both
#     motors go offline, come back configured and stay disabled.
# States are read over DDS (robstridectl status --json); a slow VM may make a
# motor flap offline before the kill, so part 1 tries up to three times.
# Exit 77 (skipped) without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
daemon=$1 sim=$2 ctl=$3 source_dir=$4
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "process-fault test"
work=$(mktemp -d)
trap 'kill -9 "${daemon_pid:-}" "${sim_pid:-}" "${dump_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() {
  echo "FAILED: $*" >&2
  for f in "$work"/*.out; do echo "--- $f" >&2; tail -20 "$f" >&2; done
  exit 1
}
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
export ROBSTRIDE_TEST_LOCK_DIR="$work/locks"
prefix="rt/process_faults_$$/"
can_timeout_ms=300  # a slow VM stalls the daemon for 100 ms at times; the motors would stop then
ctl() { "$ctl" --prefix "$prefix" "$@"; }
states() { ctl status --json 2>/dev/null | grep -o '"state":"[a-z]*"' | cut -d'"' -f4 | sort | uniq -c | xargs; }
wait_states() {  # wait_states "2 disabled": until `states` prints exactly that (10 s)
  for _ in $(seq 1 100); do
    [[ "$(states)" == "$1" ]] && return 0
    sleep 0.1
  done
  fail "waited 10 s for the motors to be '$1'; they are '$(states)'"
}
start_daemon() {
  "$daemon" --config "$work/daemon.yaml" >"$work/$1" 2>&1 &
  daemon_pid=$!
  wait_states "2 disabled"
}

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-03}
  - {id: 2, model: rs-00}
YAML
cat >"$work/daemon.yaml" <<YAML
dds:
  topic_prefix: $prefix
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 200, motor_can_timeout_ms: $can_timeout_ms}
      - {name: elbow, id: 2, model: rs-00, rate_hz: 200, motor_can_timeout_ms: $can_timeout_ms}
YAML

"$sim" --config "$work/motors.yaml" --interface vcan0 >"$work/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 1 100); do grep -q "motor(s) on vcan0" "$work/sim.out" && break; sleep 0.05; done

# 1. SIGKILL the daemon while both motors run. Returns 2 when a motor was not
# running at the moment of the kill (a flap on a slow machine): try again.
kill_daemon_while_running() {
  start_daemon "daemon$1.out"
  candump -L vcan0 >"$work/dump$1.txt" &
  dump_pid=$!
  # candump has no ready signal; the daemon's polls show it is listening.
  for _ in $(seq 1 100); do [[ -s "$work/dump$1.txt" ]] && break; sleep 0.05; done
  cansend vcan0 1800FD01#0102030405060100  # active reports on: the motors' own word on their mode
  cansend vcan0 1800FD02#0102030405060100
  ctl enable shoulder elbow >/dev/null || return 2
  kill -9 "$daemon_pid"
  wait "$daemon_pid" 2>/dev/null || true
  daemon_pid=
  cansend vcan0 7FF#  # marks the moment the daemon was gone; the motors ignore standard frames
  # Until both motors have reported reset (type 24 with reset mode bits) after the marker.
  for _ in $(seq 1 100); do
    awk '/ 7FF#/ { m = 1; next } m && / 180001FD#/ { a = 1 } m && / 180002FD#/ { b = 1 } END { exit !(a && b) }' \
      "$work/dump$1.txt" && break
    sleep 0.05
  done
  kill "$dump_pid"
  wait "$dump_pid" 2>/dev/null || true
  dump_pid=
  local killed
  killed=$(grep -m1 " 7FF#" "$work/dump$1.txt" | sed 's/^(\([0-9.]*\)).*/\1/') || fail "no marker frame in the dump"
  "$ctl" decode --model rs-03 <"$work/dump$1.txt" >"$work/decoded$1.out" 2>/dev/null || true  # the marker does not decode
  awk -v killed="$killed" -v timeout_ms="$can_timeout_ms" '
    { t = substr($1, 2, length($1) - 2) + 0 }
    / active_report / {
      match($0, /motor_id=[0-9]+/); id = substr($0, RSTART + 9, RLENGTH - 9)
      mode = ($0 ~ /mode=run/) ? "run" : "reset"
      if (t < killed) { at_kill[id] = mode; next }
      if (mode == "reset" && !(id in reset)) reset[id] = t
      next
    }
    / (feedback|param_read_reply|device_id_reply|fault_report|version_reply) / { next }
    t < killed { last_host_frame = t; next }
    { host_frames++ }
    END {
      for (id = 1; id <= 2; id++) if (at_kill[id] != "run") { printf "motor %d was not running when the daemon was killed\n", id; exit 2 }
      if (host_frames > 0) { printf "FAILED: %d frames from a host after the daemon died\n", host_frames; exit 1 }
      for (id = 1; id <= 2; id++) {
        if (!(id in reset)) { printf "FAILED: motor %d never dropped to reset\n", id; exit 1 }
        printf "motor %d: reset %.0f ms after the daemon'"'"'s last frame (canTimeout %d ms)\n", id, (reset[id] - last_host_frame) * 1000, timeout_ms
      }
    }' "$work/decoded$1.out"
}
result=2
for attempt in 1 2 3; do
  result=0
  kill_daemon_while_running "$attempt" || result=$?
  [[ $result -ne 2 ]] && break
  echo "attempt $attempt: a motor was not running at the kill; again"
done
[[ $result -eq 0 ]] || fail "SIGKILL of robstrided (see above)"
echo "injected: SIGKILL of robstrided with 2 motors enabled; lost: nothing — both motors stopped by their canTimeout"

# 2. SIGKILL robstride-sim under a running daemon, then start it again.
start_daemon "daemon_sim_restart.out"
ctl enable shoulder elbow >/dev/null || fail "enable before the sim restart"
kill -9 "$sim_pid"
wait "$sim_pid" 2>/dev/null || true
wait_states "2 offline"
"$sim" --config "$work/motors.yaml" --interface vcan0 >"$work/sim2.out" 2>&1 &
sim_pid=$!
wait_states "2 disabled"
[[ $(ctl status --json | grep -o '"configured":true' | wc -l) -eq 2 ]] || fail "the motors came back unconfigured"
kill -TERM "$daemon_pid"
status=0
wait "$daemon_pid" || status=$?
daemon_pid=
[[ $status -eq 0 ]] || fail "daemon exited $status after SIGTERM"
echo "injected: SIGKILL and restart of robstride-sim; lost: nothing — both motors offline, back configured, left disabled"
