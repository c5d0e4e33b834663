# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Sourced by the vcan test scripts after require_vcan: a work directory, the environment every one
# of them needs, and robstride-sim, candump and robstrided started on vcan0 and waited for. The
# serial-adapter test sources it too, for all but the vcan0 helpers.
# Whatever the script left running in the background is stopped when it exits, however it exits,
# and waited for: a daemon still stopping its motors would otherwise send frames into the next
# test's bus. Needs $source_dir, the source tree.
work=$(mktemp -d)
stop_background() {
  local pids pid alive
  pids=$(jobs -p)
  [[ -n $pids ]] || return 0
  # shellcheck disable=SC2086  # one PID per word
  kill $pids 2>/dev/null || true
  # A daemon waits half a second for its motors to confirm the stop; one still there after 30 s hangs.
  for _ in $(seq 1 600); do
    alive=0
    for pid in $pids; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || return 0
    sleep 0.05
  done
  # shellcheck disable=SC2086
  kill -KILL $pids 2>/dev/null || true
}
trap 'stop_background; rm -rf "$work"' EXIT
# The daemon's and the simulator's last words come with every failure: inside the VM they are
# the only witness.
fail() {
  echo "FAILED: $*" >&2
  local log
  for log in "$work/daemon.out" "$work/sim.out"; do
    [[ -s $log ]] && { echo "--- last lines of $(basename "$log"):" >&2; tail -n 15 "$log" >&2; }
  done
  exit 1
}
export ROBSTRIDE_TEST_LOCK_DIR="$work/locks"
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"

# wait_for PATTERN FILE: until FILE matches the extended regex PATTERN (30 s at most).
wait_for() {
  for _ in $(seq 1 600); do grep -Eq -e "$1" "$2" && return; sleep 0.05; done
  fail "never saw '$1' in $2: $(tail -n 20 "$2")"
}

# start_sim SIM CONFIG: robstride-sim with CONFIG's motors on vcan0, output in $work/sim.out.
start_sim() {
  "$1" --config "$2" --interface vcan0 >"$work/sim.out" 2>&1 &
  wait_for "motor\(s\) on vcan0" "$work/sim.out"
}

# start_candump: every frame on vcan0 into $work/dump.log, from a frame the dump is seen to hold on.
start_candump() {
  candump -L vcan0 >"$work/dump.log" &
  for _ in $(seq 1 100); do
    cansend vcan0 7FF#00
    grep -q "7FF#00" "$work/dump.log" && return
    sleep 0.05
  done
  fail "candump on vcan0 shows no frame"
}

# start_daemon DAEMON CONFIG READY: robstrided on CONFIG, output in $work/daemon.out, until its log
# matches READY; sets daemon_pid.
start_daemon() {
  "$1" --config "$2" >"$work/daemon.out" 2>&1 &
  daemon_pid=$!
  wait_for "$3" "$work/daemon.out"
}
