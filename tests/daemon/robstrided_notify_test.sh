#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided under a stand-in for systemd's notification socket: READY=1, STATUS= and
# WATCHDOG=1 arrive; when the sim bus makes the bus thread hang (action: host_stall),
# the status says so and the WATCHDOG=1 pings stop. Conditions are polled; timeouts
# only end a failing run.
set -euo pipefail
daemon=$1 listener=$2 source_dir=$3
work=$(mktemp -d)
trap 'kill -9 "${pid:-}" 2>/dev/null || true; kill "${listener_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/notify.log" "$work/daemon.out" >&2 || true; exit 1; }
wait_for() {  # wait_for PATTERN: until the notification log has a line matching PATTERN (-E)
  for _ in $(seq 1 600); do grep -Eq "$1" "$work/notify.log" && return; sleep 0.05; done
  fail "no notification matching '$1'"
}
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"

cat >"$work/stall.yaml" <<YAML
dds: {topic_prefix: rt/notify_test_$$/}
buses:
  - name: arm
    interface: sim
    motors:
      - name: shoulder
        id: 1
        model: rs-00
        rate_hz: 100
        sim:
          faults: [{at: 3.0, action: host_stall, duration: 60}]
YAML
"$listener" "$work/notify.sock" >"$work/notify.log" &
listener_pid=$!
for _ in $(seq 1 100); do [[ -S $work/notify.sock ]] && break; sleep 0.02; done
NOTIFY_SOCKET="$work/notify.sock" WATCHDOG_USEC=1000000 "$daemon" --config "$work/stall.yaml" >"$work/daemon.out" 2>&1 &
pid=$!

wait_for "^READY=1$"
after_ready=$(grep -A1 "^READY=1$" "$work/notify.log")
[[ $after_ready == *"STATUS=1 bus(es), 1/1 motor(s) online, 1 configured"* ]] || fail "READY=1 came without the summary"
wait_for "^WATCHDOG=1$"
wait_for "^STATUS=bus thread stalled, no loop step for: arm"
first_stall=$(grep -n "^STATUS=bus thread stalled" "$work/notify.log" | head -1 | cut -d: -f1)
# Each supervisor tick during the stall says how long: wait for four more, then look for pings among them.
for _ in $(seq 1 600); do
  [[ $(grep -c "^STATUS=bus thread stalled" "$work/notify.log") -ge 5 ]] && break
  sleep 0.05
done
[[ $(grep -c "^STATUS=bus thread stalled" "$work/notify.log") -ge 5 ]] || fail "the stall was not reported on each tick"
pings_after=$(tail -n "+$first_stall" "$work/notify.log" | grep -c "^WATCHDOG=1$" || true)
[[ $pings_after -eq 0 ]] || fail "$pings_after WATCHDOG=1 ping(s) after the bus thread stalled"
echo "robstrided under NOTIFY_SOCKET: READY with the summary, watchdog pings, and none once the bus thread stalled"
