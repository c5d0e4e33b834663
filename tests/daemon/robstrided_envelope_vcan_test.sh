#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The safety envelope on vcan0 against robstride-sim, with candump as the witness
# of every frame the daemon sent: forged feedback from another node never becomes
# a hold target, an MIT velocity through the position limit never leaves the
# limits, canTimeout goes out only with its configured value, and replies that
# jump further than the motor can move become an "implausible feedback" fault.
# Exit 77 (skipped) without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
daemon=$1 sim=$2 ctl=$3 source_dir=$4
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "robstrided envelope vcan test"
source "$(dirname "$0")/../lib/vcan_rig.sh"
prefix="rt/envelope_vcan_$$/"
ctl() { "$ctl" --prefix "$prefix" --timeout 20 "$@"; }
# wait_state PATTERN: until `status elbow` matches. A daemon that exited fails it at once; one that
# does not answer fails it after 150 s, named, instead of at the VM's timeout with nothing said.
wait_state() {
  local give_up=$((SECONDS + 150))
  while ((SECONDS < give_up)); do
    kill -0 "$daemon_pid" 2>/dev/null || fail "robstrided exited while elbow was to reach '$1'"
    "$ctl" --prefix "$prefix" --timeout 5 status elbow 2>&1 | grep -Eq -e "$1" && return
    sleep 0.05
  done
  fail "elbow never reached '$1': $(ctl status elbow 2>&1); the move said: $(tail -n 5 "$work/move.out")"
}
# wait_position_above P: until elbow's measured position is above P, with the same bounds.
wait_position_above() {
  local give_up=$((SECONDS + 150)) position
  while ((SECONDS < give_up)); do
    kill -0 "$daemon_pid" 2>/dev/null || fail "robstrided exited while elbow was to pass $1 rad"
    position=$("$ctl" --prefix "$prefix" --timeout 5 status elbow --json 2>/dev/null |
      sed -nE 's/.*"position":([-0-9.e]+).*/\1/p')
    [[ -n $position ]] && awk -v p="$position" -v above="$1" 'BEGIN { exit !(p > above) }' && return
    sleep 0.05
  done
  fail "elbow never passed $1 rad: $(ctl status elbow 2>&1); the move said: $(tail -n 5 "$work/move.out")"
}

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-00}
YAML
cat >"$work/daemon.yaml" <<YAML
dds: {topic_prefix: $prefix}
buses:
  - name: arm
    interface: vcan0
    motors:
      - name: elbow
        id: 1
        model: rs-00
        rate_hz: 100
        mode: mit
        limits: {position: [-1, 1], velocity: 10, kp: 20, kd: 3}
        command_timeout_ms: 200
        on_timeout: hold
        motor_can_timeout_ms: 200
YAML
start_sim "$sim" "$work/motors.yaml"
start_candump
start_daemon "$daemon" "$work/daemon.yaml" "configure elbow.*: ok"

# canTimeout 0 is refused, and only the configured value (200 ms = 4000 ticks) ever goes out.
status=0
ctl param set elbow canTimeout 0 >"$work/owned.out" 2>&1 || status=$?
[[ $status -eq 1 ]] || fail "param set canTimeout 0 exited $status: $(cat "$work/owned.out")"
grep -q "motor_can_timeout_ms" "$work/owned.out" || fail "the refusal does not name the key: $(cat "$work/owned.out")"

# An MIT velocity of 8 rad/s with kd only (every field inside its limit) pushes towards +1.
"$ctl" --prefix "$prefix" --timeout 20 move elbow --mode mit --velocity 8 --kd 2 --duration 60 \
  >"$work/move.out" 2>&1 &
move_pid=$!
wait_state "elbow .* enabled"
# The approach brake may stop the joint short of +1 or let its momentum carry it past (and the
# daemon say so); either way it comes to stand within the 0.1 rad approach band or beyond.
wait_position_above 0.85

# Another node claims, as motor 1 to host 0xAA, that the joint is at +11 rad.
cansend vcan0 7FE#01
for _ in $(seq 1 20); do cansend vcan0 028001AA#F0037FFF7FFF0100; done
# The controller dies: the command timeout holds the joint where the daemon trusts it is.
kill -KILL "$move_pid"
wait_state "elbow .* timeout"
cansend vcan0 7FE#02
wait_for "7FE#02" "$work/dump.log"
mit_after() {  # MIT frames in the dump after marker $1 (up to marker $2, if given)
  local end='$'
  [[ -n ${2:-} ]] && end="/ $2\$/"
  sed -n "/ $1\$/,${end}p" "$work/dump.log" | grep -cE " 01[0-9A-F]{6}#" || true
}
for _ in $(seq 1 600); do [[ $(mit_after 7FE#02) -ge 20 ]] && break; sleep 0.05; done

# Replies to this daemon's host that jump from about +1 to +11 rad between two polls.
for _ in $(seq 1 50); do
  cangen vcan0 -e -I 028001FD -D F0037FFF7FFF0100 -L 8 -g 0 -n 8
  grep -q "implausible feedback" "$work/daemon.out" && break
  sleep 0.1
done
grep -q "implausible feedback" "$work/daemon.out" || fail "forged jumps were not reported: $(tail "$work/daemon.out")"
cansend vcan0 7FE#03
wait_for "7FE#03" "$work/dump.log"

grep -E " [0-9A-F]{8}#" "$work/dump.log" >"$work/extended.log"
"$ctl" decode --model rs-00 --host-id 0xFD --json <"$work/extended.log" >"$work/decoded.json"
mit_frames=$(grep -c '"comm_type":1,' "$work/decoded.json" || true)
[[ $mit_frames -ge 20 ]] || fail "only $mit_frames MIT frames went out"
outside=$(grep '"comm_type":1,' "$work/decoded.json" |
  sed -E 's/.*"position":([-0-9.e]+).*/\1/' | awk '$1 < -1.0005 || $1 > 1.0005' | head -n 3)
[[ -z $outside ]] || fail "MIT frames outside limits.position [-1, 1]: $outside"
hold_frames=$(mit_after 7FE#02 7FE#03)
[[ $hold_frames -ge 20 ]] || fail "only $hold_frames hold frames after the controller died"
bad_timeout=$(grep -E " 1200FD01#2870" "$work/dump.log" | grep -v "#28700000A00F0000" | head -n 3 || true)
[[ -z $bad_timeout ]] || fail "canTimeout written with another value: $bad_timeout"
grep -q " 1200FD01#28700000A00F0000" "$work/dump.log" || fail "canTimeout was never written"
# The forged feedback said +11 rad. The real joint may stand past its limit of 1: the envelope
# acts 0.1 rad (position_limit_margin) past it, on a reply up to one 10 ms slot old, with the
# next frame up to one slot later, at 8 rad/s (0.26 rad), plus braking. Anything near +11 is a
# forged position trusted.
position=$(ctl status elbow --json | sed -E 's/.*"position":([-0-9.e]+).*/\1/')
awk -v p="$position" 'BEGIN { exit !(p > -1.5 && p < 1.5) }' || fail "elbow's trusted position is $position"
echo "robstrided envelope on vcan0: $mit_frames MIT frames all inside [-1, 1] ($hold_frames while holding after forged +11 rad feedback), canTimeout only 4000 ticks, forged jumps faulted as implausible feedback"
