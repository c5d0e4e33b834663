#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Foreign CAN traffic on vcan0 is shed and counted: three cangen floods (-g 0) from ids no motor
# is configured at, while robstrided runs two motors of robstride-sim at 200 Hz. The per-motor
# kernel filters keep the flood out of the daemon; a scan opens them (it listens to every id),
# and then the diagnostics' foreign_frames must show the flood. Both motors stay online, and the
# period error p99 under the flood is reported against its value without it (asserted, at most
# 1.5 x, only with ROBSTRIDE_TIMING_ASSERT=1: a VM's CPU is too noisy for CI to decide on it). Exit 77 (skipped)
# without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
daemon=$1
sim=$2
ctl=$3
source_dir=$4
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "robstrided flood vcan test"
source "$(dirname "$0")/../lib/vcan_rig.sh"
command -v cangen >/dev/null || fail "cangen (can-utils) is not installed"
flooders=()
prefix="rt/flood$$/"

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 1, model: rs-03}
  - {id: 2, model: rs-00}
YAML
cat >"$work/daemon.yaml" <<YAML
dds: {topic_prefix: $prefix}
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 200}
      - {name: elbow, id: 2, model: rs-00, rate_hz: 200}
YAML
start_sim "$sim" "$work/motors.yaml"
start_daemon "$daemon" "$work/daemon.yaml" "ready: 1 bus\(es\), 2/2 motor\(s\) online"

# FIELD of the next N diagnostics samples (one a second), one per line.
diagnostics() {
  "$ctl" --prefix "$prefix" diagnostics -f --json --duration "$1" 2>/dev/null |
    python3 -c '
import json, sys
for line in sys.stdin:
    d = json.loads(line)
    online = sum(1 for m in d["motors"] if m["feedback_age_ns"] >= 0 and m["feedback_age_ns"] < 200_000_000)
    print(d["period_error_ns"]["p99"], d["foreign_frames"], online)'
}
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

diagnostics 4 >"$work/quiet"
[[ $(wc -l <"$work/quiet") -ge 2 ]] || fail "no diagnostics from the daemon: $(cat "$work/quiet")"
quiet_p99=$(cut -d' ' -f1 "$work/quiet" | median)
foreign_before=$(tail -1 "$work/quiet" | cut -d' ' -f2)

# At nice 19: on a real bus the flooding node is another computer, not a rival for this one's CPUs.
for id in 123 456 789; do
  nice -n 19 cangen vcan0 -g 0 -I "$id" -L 8 -D r &
  flooders+=($!)
done
sleep 1
# Filters on: the flood never reaches the bus thread, and both motors stay online.
diagnostics 4 >"$work/flood"
[[ $(wc -l <"$work/flood") -ge 2 ]] || fail "no diagnostics under the flood: $(cat "$work/flood")"
flood_p99=$(cut -d' ' -f1 "$work/flood" | median)
online=$(tail -1 "$work/flood" | cut -d' ' -f3)
[[ "$online" == 2 ]] || { cat "$work/daemon.out"; fail "$online of 2 motors answered under the flood"; }
# A scan lifts the filters for its probes (it listens to every id): the flood reaches the bus
# thread, is counted, and costs it a few wake-ups per slot. (The socket's buffer may overflow
# meanwhile and drop replies too: that is the flood's, and the scan's answer says what it found.)
"$ctl" --prefix "$prefix" scan arm --end-id 30 >"$work/scan.out" 2>&1 || true
diagnostics 2 >"$work/scanned"
kill "${flooders[@]}" 2>/dev/null || true
flooders=()
foreign_after=$(tail -1 "$work/scanned" | cut -d' ' -f2)
flooded=$((foreign_after - foreign_before))
ratio=$(python3 -c "print(f'{max($flood_p99, 1) / max($quiet_p99, 1):.2f}')")
echo "period error p99: ${quiet_p99} ns quiet, ${flood_p99} ns under the flood (${ratio} x); foreign frames +${flooded}"
((flooded > 1000)) || { cat "$work/scan.out"; fail "foreign_frames grew by $flooded with the filters lifted"; }
if [[ "${ROBSTRIDE_TIMING_ASSERT:-}" == 1 ]]; then
  python3 -c "import sys; sys.exit(0 if $ratio <= 1.5 else 1)" || fail "p99 under the flood is ${ratio} x the quiet one"
fi
# The flood over, both motors answer again.
for _ in $(seq 1 100); do
  online=$(diagnostics 1 | tail -1 | cut -d' ' -f3)
  [[ "$online" == 2 ]] && break
done
[[ "$online" == 2 ]] || { cat "$work/daemon.out"; fail "$online of 2 motors answer after the flood"; }
kill -TERM "$daemon_pid"
wait "$daemon_pid"
grep -q "stopped 2 of 2 motor(s)" "$work/daemon.out" || { cat "$work/daemon.out"; fail "stops not confirmed"; }
echo "robstrided on vcan0: a three-id flood counted (+${flooded} foreign frames), both motors online, p99 ${ratio} x"
