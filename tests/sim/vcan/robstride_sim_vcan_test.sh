#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstride-sim on vcan0 with can-utils as the peer: two motors (1 rs-03,
# 2 rs-00) answer a type-0 ping and a type-17 read of loc_kp, as candump sees
# them; beside them motor 3 speaks the MIT protocol (11-bit frames) and answers
# an enable with a status from host id 0xFD, and the sim stops cleanly on SIGTERM. Exit 77 (skipped) without vcan0,
# unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
sim=$1
source "$(dirname "$0")/../../lib/require_vcan.sh"
require_vcan "robstride-sim vcan test"

work=$(mktemp -d)
trap 'kill "${dump_pid:-}" "${sim_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-03}
  - {id: 2, model: rs-00}
  - {id: 3, model: rs-02, protocol: mit}
YAML

candump -L vcan0 >"$work/dump" &
dump_pid=$!
"$sim" --config "$work/motors.yaml" --interface vcan0 --log "$work/sim.log" >"$work/sim.out" 2>&1 &
sim_pid=$!

# Wait (bounded) for a condition, polling: the timeout only ends a failing run.
wait_for() {
  for _ in $(seq 1 100); do
    if eval "$1"; then return 0; fi
    sleep 0.05
  done
  echo "FAILED: timed out waiting for: $1" >&2
  echo "--- candump:" >&2; cat "$work/dump" >&2
  echo "--- robstride-sim:" >&2; cat "$work/sim.out" >&2
  return 1
}

wait_for 'grep -q "motor(s) on vcan0" "$work/sim.out"'
# candump may start listening after the first ping: repeat it until answered.
for _ in $(seq 1 20); do
  cansend vcan0 0000FD01#0000000000000000
  grep -q " 000001FE#" "$work/dump" && break
  sleep 0.1
done
wait_for 'grep -q " 000001FE#" "$work/dump"'
cansend vcan0 1100FD02#1E70000000000000
# loc_kp of an RS-00 defaults to 40.0 = 0x42200000, little-endian in bytes 4..7.
wait_for 'grep -q " 110002FD#1E70000000002042" "$work/dump"'

# The MIT-protocol motor: enable (FF…FF FC on id 3), answered by a status from 0x0FD whose byte 0
# is the motor's id and whose byte 6 says "run" (bits 7–6 = 2); it ignores the private ping.
cansend vcan0 0000FD03#0000000000000000
cansend vcan0 003#FFFFFFFFFFFFFFFC
wait_for 'grep -Eq " 0FD#03[0-9A-F]{10}[89AB][0-9A-F]{3}$" "$work/dump"'
if grep -q " 000003FE#" "$work/dump"; then
  echo "FAILED: the MIT-protocol motor answered a private-protocol ping" >&2
  exit 1
fi

kill -TERM "$sim_pid"
status=0
wait "$sim_pid" || status=$?
sim_pid=
[[ $status -eq 0 ]] || { echo "FAILED: robstride-sim exited $status on SIGTERM" >&2; cat "$work/sim.out" >&2; exit 1; }
grep -q "stopped by signal 15" "$work/sim.out" || { echo "FAILED: no clean-stop message" >&2; exit 1; }
# The --log file holds the same traffic in candump -L form.
grep -q " 110002FD#1E70000000002042" "$work/sim.log" || { echo "FAILED: reply missing from --log" >&2; exit 1; }
grep -q " 1100FD02#1E70000000000000" "$work/sim.log" || { echo "FAILED: request missing from --log" >&2; exit 1; }
echo "robstride-sim answered the ping from motor 1, loc_kp = 40.0 from motor 2 and an MIT enable from motor 3;" \
  "clean stop on SIGTERM"
