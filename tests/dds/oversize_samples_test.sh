#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A peer's oversize samples cost robstrided nothing it keeps: a client built from an older IDL
# (unbounded strings) sends two requests of 2 x 200 MiB strings, then 400 requests one byte over
# a bound. The daemon runs on a Cyclone configuration without any sample limit of its own, so the
# limits it applies itself are what is tried. Its peak RSS stays within 10 MB of before, Cyclone's
# 402 complaints make at most four log lines, and the diagnostics count 402 dropped samples.
set -euo pipefail
daemon=$1
sender=$2
ctl=$3
source_dir=$4
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
prefix="rt/oversize$$/"
sed "s|topic_prefix: rt/robstride/|topic_prefix: $prefix|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
grep -q "$prefix" "$work/sim.yaml" || fail "config/sim.yaml changed: its topic_prefix line was not found"
sed '/<Internal>/,/<\/Internal>/d' "$source_dir/config/cyclonedds.xml" >"$work/unlimited.xml"
! grep -q MaxSampleSize "$work/unlimited.xml" || fail "the unlimited configuration still limits samples"
export CYCLONEDDS_URI="file://$work/unlimited.xml"

"$daemon" --config "$work/sim.yaml" >"$work/log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do grep -q "ready: " "$work/log" && break; sleep 0.05; done
grep -q "ready: " "$work/log" || { cat "$work/log"; fail "the daemon did not become ready"; }
kib() { awk -v key="$1:" '$1 == key { print $2 }' /proc/"$pid"/status; }
before=$(kib VmRSS)
# The sender's own Cyclone must let 400 MiB samples out.
CYCLONEDDS_URI="file://$work/unlimited.xml,<Internal><MaxSampleSize>2147483647B</MaxSampleSize></Internal>" \
  "$sender" "${prefix}request" 200 2 400 || fail "the sender failed"
dropped=
for _ in $(seq 1 200); do
  dropped=$("$ctl" --prefix "$prefix" diagnostics --json 2>/dev/null | sed -n 's/.*"dropped_samples":\([0-9]*\).*/\1/p' | head -1)
  [[ "$dropped" == 402 ]] && break
  sleep 0.1
done
[[ "$dropped" == 402 ]] || { cat "$work/log"; fail "diagnostics count ${dropped:-no} dropped samples, not 402"; }
peak=$(kib VmHWM)
after=$(kib VmRSS)
echo "RSS before ${before} KiB, after ${after} KiB, peak ${peak} KiB"
if [[ -n "${ROBSTRIDE_SANITIZED:-}" ]]; then
  echo "RSS bound not checked: a ${ROBSTRIDE_SANITIZED} sanitizer build keeps freed memory in its own allocator"
else
  ((peak - before <= 10240)) || fail "the peak RSS grew by $((peak - before)) KiB (more than 10 MB)"
  ((after - before <= 10240)) || fail "RSS grew by $((after - before)) KiB and stayed"
fi
lines=$(grep -c "Cyclone DDS:" "$work/log" || true)
((lines >= 1 && lines <= 4)) || { cat "$work/log"; fail "$lines log lines from Cyclone for 402 dropped samples"; }
grep -q "dropping oversize" "$work/log" || { cat "$work/log"; fail "the oversize drop was not logged"; }
kill -TERM "$pid"
wait "$pid"
pid=
grep -q "stopped 4 of 4 motor(s)" "$work/log" || { cat "$work/log"; fail "the daemon did not stop every motor"; }
echo "robstrided: 2 x 400 MiB and 400 out-of-bound samples dropped early, counted (402) and logged in $lines lines"
