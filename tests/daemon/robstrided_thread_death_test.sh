#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# No silent death: an exception in any of robstrided's threads (a bus thread, the DDS intake,
# the DDS publisher, the main thread) is logged with the thread's name, every motor is stopped and
# confirmed, and the daemon exits with code 4. The daemon under test is robstrided built with the
# test fault points (tests/daemon/fault_injection.cpp). Conditions are polled; timeouts only end a
# failing run.
set -euo pipefail
daemon=$1
source_dir=$2
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
# A topic prefix of its own: no other test's client takes this daemon for theirs.
sed "s|topic_prefix: rt/robstride/|topic_prefix: rt/death$$/|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
grep -q "rt/death$$/" "$work/sim.yaml" || fail "config/sim.yaml changed: its topic_prefix line was not found"

for thread in bus:sim_arm dds-intake dds-publish main; do
  log="$work/$thread.log"
  rm -f "$work/trigger"
  ROBSTRIDE_FAULT_THREAD=$thread ROBSTRIDE_FAULT_TRIGGER="$work/trigger" \
    "$daemon" --config "$work/sim.yaml" >"$log" 2>&1 &
  pid=$!
  for _ in $(seq 1 200); do grep -q "ready: " "$log" && break; sleep 0.05; done
  grep -q "ready: " "$log" || { cat "$log"; fail "$thread: the daemon did not become ready"; }
  touch "$work/trigger"
  for _ in $(seq 1 400); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
  kill -0 "$pid" 2>/dev/null && { cat "$log"; fail "$thread: still running 20 s after its thread threw"; }
  status=0
  wait "$pid" || status=$?
  pid=
  [[ $status -eq 4 ]] || { cat "$log"; fail "$thread: exited $status, not 4"; }
  grep -q "thread $thread ended by an exception: injected by the test in $thread; stopping every motor" "$log" ||
    { cat "$log"; fail "$thread: no log line naming the thread and the exception"; }
  grep -q "stopped 4 of 4 motor(s)" "$log" || { cat "$log"; fail "$thread: not every motor confirmed stopped"; }
done
echo "robstrided: an exception in bus:sim_arm, dds-intake, dds-publish and main is logged, stops every motor, exit 4"
