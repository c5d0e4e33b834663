#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided on vcan0 against robstride-sim: the bus lock refuses a second
# daemon naming the first one's PID, and SIGTERM stops both motors with
# confirmation. Exit 77 (skipped) without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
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
YAML
cat >"$work/daemon.yaml" <<'YAML'
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 200}
      - {name: elbow, id: 2, model: rs-00, rate_hz: 200}
YAML

start_sim "$sim" "$work/motors.yaml"
start_daemon "$daemon" "$work/daemon.yaml" "running 1 bus\(es\), 2 motor\(s\)"

status=0
"$daemon" --config "$work/daemon.yaml" 2>"$work/second.err" || status=$?
[[ $status -eq 1 ]] || fail "a second daemon on vcan0 exited $status, not 1"
grep -q "CAN interface 'vcan0' is owned by robstrided (PID $daemon_pid" "$work/second.err" ||
  { cat "$work/second.err"; fail "the second daemon did not name the owner"; }

kill -TERM "$daemon_pid"
status=0
wait "$daemon_pid" || status=$?
[[ $status -eq 0 ]] || { cat "$work/daemon.out"; fail "daemon exited $status after SIGTERM"; }
grep -q "stopped 2 of 2 motor(s)" "$work/daemon.out" || { cat "$work/daemon.out"; fail "stops not confirmed"; }
echo "robstrided on vcan0: lock refused a second daemon with the owner's PID; SIGTERM stopped 2 of 2 motors"
