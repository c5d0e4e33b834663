#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstridectl's direct mode and MotorBridge forms on vcan0 against robstride-sim, with
# candump as the independent witness of what went on the bus; then the same forms through
# robstrided once it owns vcan0, and --direct refused naming its PID.
# Exit 77 (skipped) without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
ctl=$1 sim=$2 daemon=$3 source_dir=$4
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "robstridectl vcan test"
source "$(dirname "$0")/../lib/vcan_rig.sh"
motor=(--vendor robstride --channel vcan0 --model rs-00 --motor-id 1 --feedback-id 0xFD)
# expect STATUS PATTERN ARGS…: robstridectl ARGS exits STATUS and its whole output matches PATTERN (-Ez).
expect() {
  local want=$1 pattern=$2 out status=0
  shift 2
  out=$("$ctl" "$@" 2>&1) || status=$?
  [[ $status -eq $want ]] || fail "robstridectl $* exited $status, not $want: $out"
  grep -Ezq -e "$pattern" <<<"$out" || fail "robstridectl $*: $out"
}
# Marker frames (standard ids, which no RobStride frame uses) bracket a command in the dump.
mark_count=0
mark() {
  mark_count=$((mark_count + 1))
  local frame
  frame=$(printf '7%02X#%02X' "$mark_count" "$mark_count")
  cansend vcan0 "$frame"
  for _ in $(seq 1 200); do grep -q " ${frame}\$" "$work/dump.log" && return; sleep 0.01; done
  fail "candump never saw marker $frame"
}
frames_between() {  # frames candump saw between markers $1 and $2
  awk -v a="$(printf '7%02X#' "$1")" -v b="$(printf '7%02X#' "$2")" \
    'index($3, b) == 1 { inside = 0 } inside { n++ } index($3, a) == 1 { inside = 1 } END { print n + 0 }' \
    "$work/dump.log"
}

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-00}
  - {id: 2, model: rs-06}
YAML
start_sim "$sim" "$work/motors.yaml"
start_candump

# The MotorBridge forms, direct (no daemon owns vcan0).
expect 0 "mechPos \(0x7019\) = " robstride-read-param --channel vcan0 --model rs-06 --motor-id 2 --feedback-id 0xFD \
  --param-id 0x7019 --type f32
expect 2 "--type u8 disagrees with the table: mechPos \(0x7019\) is f32" robstride-read-param --channel vcan0 \
  --model rs-06 --motor-id 2 --param-id 0x7019 --type u8
expect 0 "damper \(0x702A\) = 1, read back" robstride-write-param --channel vcan0 --model rs-06 --motor-id 2 \
  --feedback-id 0xFD --param-id 0x702A --type u8 --value 1 --verify 1 --store 1
expect 0 "2 motor\(s\) found" scan --vendor robstride --channel vcan0 --start-id 1 --end-id 20 \
  --feedback-ids 0xFD,0xFF,0xFE,0x00,0xAA
expect 0 "(motor 1: run, position .*){2}" run "${motor[@]}" --mode enable --loop 2 --dt-ms 10
expect 0 "disable motor 1: ok" run "${motor[@]}" --mode disable

# set-zero without --zero-exp 1, and zero without --confirm: refused, and nothing on the bus.
mark
expect 2 "nothing sent.*--zero-exp 1" run "${motor[@]}" --mode set-zero --loop 1 --dt-ms 100
mark
expect 2 "--confirm" --direct vcan0 zero 1
mark
[[ $(frames_between 1 2) -eq 0 ]] || fail "run --mode set-zero without --zero-exp 1 put frames on the bus"
[[ $(frames_between 2 3) -eq 0 ]] || fail "zero without --confirm put frames on the bus"
expect 0 "zero motor 1: ok" run "${motor[@]}" --mode set-zero --zero-exp 1 --store 1
grep -q " 0600FD01#" "$work/dump.log" || fail "no type-6 zero frame to motor 1 on the bus"

# pos-vel: limit_spd (index 0x7017, bytes 17 70) is written before loc_ref (0x7016, bytes 16 70).
mark
expect 0 "motor 1 at 1.0000 rad; left enabled" run "${motor[@]}" --mode pos-vel --pos 1.0 --vlim 4.0 --loc-kp 5 \
  --loop 1 --dt-ms 20
mark
limit_line=$(grep -n " 1200FD01#1770" "$work/dump.log" | tail -1 | cut -d: -f1)
target_line=$(grep -n " 1200FD01#1670" "$work/dump.log" | tail -1 | cut -d: -f1)
[[ -n $limit_line && -n $target_line && $limit_line -lt $target_line ]] ||
  fail "pos-vel did not write limit_spd before loc_ref (lines ${limit_line:-none}, ${target_line:-none})"
expect 0 "vel test over after 3 frame\(s\); stopped" run "${motor[@]}" --mode vel --vel 1 --loop 3 --dt-ms 10
expect 0 "mit test over after 2 frame\(s\); stopped" run "${motor[@]}" --mode mit --pos 0 --kp 5 --kd 0.5 --loop 2 \
  --dt-ms 10

expect 2 "every value must be a finite number; nothing sent" run "${motor[@]}" --mode mit --kp nan --loop 1

# --direct: the admin commands by CAN id.
expect 0 "param set vcan0:1: ok: limit_spd \(0x7017\) = 3.5, read back" --direct vcan0 param set 1 limit_spd 3.5 --verify
expect 0 "\"value\":3.5" --direct vcan0 param get 1 limit_spd --json
expect 0 "version vcan0:2: ok: firmware " --direct vcan0 version 2
expect 1 "param get vcan0:9: timeout.*is the motor powered" --direct vcan0 --reply-timeout-ms 20 param get 9 limit_spd
# Telemetry without a daemon: polled with parameter reads, which change nothing on the motor.
expect 0 "polled with parameter reads.*vcan0:1 +run_mode [0-9] .*position +-?[0-9.]+ rad.*vcan0:2 +run_mode" \
  --direct vcan0 status 1 2
expect 0 '"answered":true.*"position":' --direct vcan0 status 1 --json
expect 1 "vcan0:9 +no answer" --direct vcan0 --reply-timeout-ms 20 status 9
expect 2 "name the motors by CAN id" --direct vcan0 status
expect 0 "time_s,motor,answered,run_mode,position,velocity,current,vbus.*vcan0:1,1," --direct vcan0 record 1 -o - --duration 0.3
expect 2 "estop needs the daemon" --direct vcan0 estop
# busload listens only: the polls of a --direct status beside it are counted, with their bits.
"$ctl" busload vcan0 --duration 1.5 --json >"$work/busload.json" &
busload_pid=$!
while kill -0 "$busload_pid" 2>/dev/null; do "$ctl" --direct vcan0 status 1 >/dev/null; done
wait "$busload_pid" || fail "busload exited $?"
grep -Eq '"frames":([1-9][0-9]+)' "$work/busload.json" && grep -q '"load":0\.' "$work/busload.json" ||
  fail "busload saw no frames: $(cat "$work/busload.json")"

# Once robstrided owns vcan0: the forms go through it, and --direct is refused naming its PID.
prefix="rt/ctl_vcan_$$/"
cat >"$work/daemon.yaml" <<YAML
dds: {topic_prefix: $prefix}
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: shoulder, id: 1, model: rs-00, rate_hz: 100}
YAML
start_daemon "$daemon" "$work/daemon.yaml" "configure shoulder.*: ok"
expect 3 "owned by robstrided \(PID $daemon_pid" --direct vcan0 param get 1 limit_spd
expect 0 "param get shoulder: ok: limit_spd \(0x7017\) = 3.5" --prefix "$prefix" --timeout 20 robstride-read-param \
  --channel vcan0 --model rs-00 --motor-id 1 --param-id 0x7017 --type f32
# A --model that is not the daemon's is refused, naming the daemon's; nothing is sent.
expect 2 "--model rs-03, but robstrided drives arm:1 \(shoulder\) as an rs-00" --prefix "$prefix" --timeout 20 \
  robstride-read-param --channel vcan0 --model rs-03 --motor-id 1 --param-id 0x7017 --type f32
echo "robstridectl on vcan0: MotorBridge forms and --direct against robstride-sim, refusals silent on the bus, routed through robstrided once it owned vcan0"
