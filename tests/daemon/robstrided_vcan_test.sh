#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided on vcan0 against robstride-sim: two private-protocol motors and one on the MIT
# protocol (11-bit frames, seen by candump), the bus lock refuses a second daemon naming the
# first one's PID, and SIGTERM stops all three with confirmation. Exit 77 (skipped) without
# vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
daemon=$1
sim=$2
source_dir=$3
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "robstrided vcan test"
source "$(dirname "$0")/../lib/vcan_rig.sh"

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-03}
  - {id: 2, model: rs-00}
  - {id: 3, model: rs-02, protocol: mit}
YAML
cat >"$work/daemon.yaml" <<'YAML'
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 200}
      - {name: elbow, id: 2, model: rs-00, rate_hz: 200}
      - {name: wrist, id: 3, model: rs-02, rate_hz: 200, protocol: mit}
YAML

start_sim "$sim" "$work/motors.yaml"
start_candump
start_daemon "$daemon" "$work/daemon.yaml" "running 1 bus\(es\), 3 motor\(s\)"
wait_for "configure wrist \(arm:3\): ok" "$work/daemon.out"
# The daemon's stop poll of the MIT motor and the motor's status reply (from host id 0xFD), as
# candump decodes them: 11-bit identifiers.
wait_for "vcan0 003#FFFFFFFFFFFFFFFD" "$work/dump.log"
wait_for "vcan0 0FD#03" "$work/dump.log"
grep -Eq "vcan0 [0-9A-F]{8}#" "$work/dump.log" || fail "no 29-bit frame for the private-protocol motors"

status=0
"$daemon" --config "$work/daemon.yaml" 2>"$work/second.err" || status=$?
[[ $status -eq 1 ]] || fail "a second daemon on vcan0 exited $status, not 1"
grep -q "CAN interface 'vcan0' is owned by robstrided (PID $daemon_pid" "$work/second.err" ||
  { cat "$work/second.err"; fail "the second daemon did not name the owner"; }

kill -TERM "$daemon_pid"
status=0
wait "$daemon_pid" || status=$?
[[ $status -eq 0 ]] || { cat "$work/daemon.out"; fail "daemon exited $status after SIGTERM"; }
grep -q "stopped 3 of 3 motor(s)" "$work/daemon.out" || { cat "$work/daemon.out"; fail "stops not confirmed"; }
echo "robstrided on vcan0: an MIT-protocol motor beside two private ones; lock refused a second daemon with the owner's PID; SIGTERM stopped 3 of 3 motors"
