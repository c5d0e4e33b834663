#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# RobStride's USB-CAN serial adapter, without hardware: robstride-sim --serial-pty serves three motors
# (two on the private protocol's 29-bit frames, one on the MIT protocol's 11-bit ones) through a
# pseudo-terminal in the adapter's AT framing. robstridectl --direct serial:PATH reads a parameter
# through it; robstrided with interface serial:PATH configures all three, enables one and reads
# parameters; the adapter unplugged (the simulator gone) takes the motors offline, and plugged in
# again at the same path, now with line noise (garbage and false starts between frames, frames in
# two writes), the daemon reopens it, configures them again and reads every value right. No CAN
# needed.
set -euo pipefail
daemon=$1 sim=$2 ctl=$3 source_dir=$4
# The work directory, fail, wait_for and the test environment are the vcan tests'; nothing here
# needs vcan0. start_sim is this script's own (the simulator on a pty).
source "$(dirname "$0")/../lib/vcan_rig.sh"
link="$work/ttyUSB-robstride"
prefix="rt/serial_test_$$/"

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-03}
  - {id: 2, model: rs-00}
  - {id: 3, model: rs-02, protocol: mit}
YAML
# start_sim [ARGS…]: the simulator on the pty, with ARGS.
start_sim() {
  "$sim" --config "$work/motors.yaml" --serial-pty "$link" "$@" >"$work/sim.out" 2>&1 &
  sim_pid=$!
  wait_for "motor\(s\) on serial:$link" "$work/sim.out"
}
start_sim

# bus-check opens it as the daemon will; a missing adapter is named with what to do.
out=$("$ctl" bus-check "serial:$link") || fail "bus-check serial: exited $?: $out"
[[ $out == *"serial:$link: ok, opened at 921600 baud"* ]] || fail "bus-check serial: $out"
status=0
"$ctl" bus-check serial:/dev/ttyUSB-robstride-none >/dev/null 2>"$work/check.err" || status=$?
[[ $status -eq 1 ]] && grep -q "does not exist: is the USB-CAN adapter plugged in" "$work/check.err" ||
  fail "bus-check of a missing adapter exited $status: $(cat "$work/check.err")"

# Without the daemon: robstridectl talks to the motors itself through the adapter.
out=$("$ctl" --direct "serial:$link" --model rs-00 param get 2 loc_kp) || fail "robstridectl --direct exited $?: $out"
[[ $out == *"= 40"* ]] || fail "robstridectl --direct serial: param get: $out"

cat >"$work/daemon.yaml" <<YAML
dds: {topic_prefix: $prefix}
buses:
  - name: arm
    interface: serial:$link
    baud: 921600
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 100}
      - {name: elbow, id: 2, model: rs-00, rate_hz: 100}
      - {name: wrist, id: 3, model: rs-02, rate_hz: 100, protocol: mit}
YAML
"$daemon" --config "$work/daemon.yaml" >"$work/daemon.out" 2>&1 &
daemon_pid=$!
wait_for "running 1 bus\(es\), 3 motor\(s\)" "$work/daemon.out"
wait_for "configure wrist \(arm:3\): ok" "$work/daemon.out"
ctl=("$ctl" --prefix "$prefix" --timeout 10)
for _ in $(seq 1 200); do "${ctl[@]}" status 2>/dev/null | grep -q "elbow .*disabled" && break; sleep 0.05; done
"${ctl[@]}" status | grep -q "shoulder .*disabled" || fail "shoulder is not configured: $("${ctl[@]}" status)"
out=$("${ctl[@]}" param get shoulder loc_kp) || fail "param get through the daemon exited $?: $out"
[[ $out == *"= 60"* ]] || fail "param get shoulder loc_kp through the daemon: $out"
"${ctl[@]}" enable shoulder >/dev/null || fail "enable shoulder over the serial adapter"
# Confirmed by the motor's reply; with no client sending setpoints it then times out, as it should.
wait_for "shoulder \(arm:1\): enabling -> enabled: confirmed by the motor" "$work/daemon.out"

# A second owner of the same adapter is refused, by the same path or another one to it.
status=0
"$daemon" --config "$work/daemon.yaml" 2>"$work/second.err" >/dev/null || status=$?
[[ $status -eq 1 ]] && grep -q "serial adapter 'serial:$link' is owned by robstrided (PID $daemon_pid" "$work/second.err" ||
  fail "a second daemon on the adapter exited $status: $(cat "$work/second.err")"

# Unplugged: the simulator goes with its pty and its link.
kill -TERM "$sim_pid"
wait "$sim_pid" || true
wait_for "interface_gone" "$work/daemon.out"
for _ in $(seq 1 400); do "${ctl[@]}" status 2>/dev/null | grep -q "shoulder .*offline" && break; sleep 0.05; done
"${ctl[@]}" status | grep -q "shoulder .*offline" || fail "shoulder is not offline after the unplug: $("${ctl[@]}" status)"
# Plugged in again at the same path, with line noise before a third of the frames: reopened, every
# motor configured again and disabled, and every value read through the noise right.
start_sim --serial-noise 0.3
wait_for "reopened" "$work/daemon.out"
for motor in shoulder elbow wrist; do
  for _ in $(seq 1 400); do "${ctl[@]}" status 2>/dev/null | grep -q "$motor .*disabled" && break; sleep 0.05; done
  "${ctl[@]}" status | grep -q "$motor .*disabled" || fail "$motor did not come back disabled: $("${ctl[@]}" status)"
done
for _ in $(seq 1 5); do
  out=$("${ctl[@]}" param get shoulder loc_kp) || fail "param get through the noise exited $?: $out"
  [[ $out == *"= 60"* ]] || fail "param get shoulder loc_kp through the noise: $out"
  out=$("${ctl[@]}" param get wrist loc_kp) || fail "param get of the MIT motor through the noise exited $?: $out"
  [[ $out == *"= 40"* ]] || fail "param get wrist loc_kp through the noise: $out"
done

kill -TERM "$daemon_pid"
status=0
wait "$daemon_pid" || status=$?
[[ $status -eq 0 ]] || fail "robstrided exited $status after SIGTERM"
grep -q "stopped 3 of 3 motor(s)" "$work/daemon.out" || fail "the stops were not confirmed over the adapter"
echo "serial adapter: --direct and robstrided through a pty in the AT framing, both identifier kinds; unplug" \
  "offline, replug reopened, line noise read through"
