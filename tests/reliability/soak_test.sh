#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The real-time soak, behind a flag: ROBSTRIDE_SOAK_SECONDS=600 runs robstrided in
# real time on the in-process sim at 80 % bus load (five motors at 500 Hz,
# each streamed by its own client) for that long, sampling its memory ten
# times. As root the bus thread runs at SCHED_FIFO 80 on the last CPU, as on a robot, beside
# cyclictest on that CPU at the same priority. It passes when no slot was missed beyond
# what the machine's own stalls (cyclictest's) account for, no reply was lost
# and the RSS stayed flat over the second half (within 256 KiB). Without the flag it is skipped: it
# wants its length; .ci/run runs it for three minutes. The bus-time soak in
# reliability_tests runs in every scripts/test.
set -euo pipefail
daemon=$1 flood=$2 source_dir=$3
seconds=${ROBSTRIDE_SOAK_SECONDS:-}
if [[ -z $seconds ]]; then
  echo "SKIPPED: the real-time soak runs with ROBSTRIDE_SOAK_SECONDS=600 (ten minutes; .ci/run gives it 180)"
  exit 77
fi
if ((seconds < 60)); then
  echo "FAILED: ROBSTRIDE_SOAK_SECONDS=$seconds: the daemon reports its statistics once a minute; give 60 or more" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'kill "${pid:-}" "${flood_pid:-}" "${cyclictest_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; tail -20 "$work/daemon.out" >&2 || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/soak_$$/"
cpu=$(($(nproc) - 1))
{
  printf 'dds:\n  topic_prefix: %s\n' "$prefix"
  # The bus thread on the last CPU, and cyclictest beside it there: it sees the stalls the bus
  # thread can meet, not another CPU's.
  if [[ $(id -u) -eq 0 ]]; then printf 'realtime:\n  priority: 80\n  cpus: [%d]\n' "$cpu"; fi
  printf 'buses:\n  - name: soak\n    interface: sim\n    motors:\n'
  for id in 1 2 3 4 5; do printf '      - {name: m%d, id: %d, model: rs-00, rate_hz: 500}\n' "$id" "$id"; done
} >"$work/soak.yaml"
"$daemon" --config "$work/soak.yaml" --check | grep "limit 80 %: fits" || fail "the soak configuration does not fit the bus"
"$daemon" --config "$work/soak.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 200); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 5 ]] && break; sleep 0.05; done
"$flood" --prefix "$prefix" --motors m1,m2,m3,m4,m5 --rate 500 --seconds "$seconds" >"$work/flood.out" 2>&1 &
flood_pid=$!
# The machine's own stalls, beside the bus thread on its CPU at the same priority: a wake-up every 400 µs (the
# soak's slot spacing), histogram to 50 ms.
if [[ $(id -u) -eq 0 ]] && command -v cyclictest >/dev/null; then
  cyclictest -m -p 80 -t1 -a "$cpu" -i 400 -D "$seconds" -q -h 50000 >"$work/cyclictest.txt" 2>&1 &
  cyclictest_pid=$!
fi
rss_kib() { awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status"; }
samples=()
for _ in $(seq 1 10); do
  sleep "$(awk -v s="$seconds" 'BEGIN { print s / 10 }')"
  samples+=("$(rss_kib)")
done
status=0
wait "$flood_pid" || status=$?
flood_pid=
cat "$work/flood.out"
[[ $status -eq 0 ]] || fail "dds_flood reported a loss"
echo "robstrided RSS (KiB) every tenth of the soak: ${samples[*]}"
growth=$((samples[9] - samples[4]))
[[ $growth -le 256 ]] || fail "RSS grew $growth KiB over the second half of the soak"
kill -TERM "$pid"
wait "$pid" || fail "daemon exited $? after SIGTERM"
pid=
stats=$(grep "bus soak:" "$work/daemon.out" | tail -1)
echo "last statistics line: $stats"
[[ $stats =~ overruns\ ([0-9]+)\; ]] || fail "no overrun count in: $stats"
overruns=${BASH_REMATCH[1]}
if [[ -n ${cyclictest_pid:-} ]]; then
  wait "$cyclictest_pid" || fail "cyclictest failed: $(tail -3 "$work/cyclictest.txt")"
  # A stall that made cyclictest L µs late held every thread of its priority about L + 400 µs:
  # each of the five motors may miss ceil((L + 400) / 2000) slots in it, and no more.
  allowed=$(awk '/^# Histogram Overflows/ { over = $4 + 0 }
                 /^[0-9]+ / { if ($1 >= 1600) sum += $2 * int(($1 + 400 + 1999) / 2000) }
                 END { print 5 * (sum + 25 * over) }' "$work/cyclictest.txt")
  echo "overruns: $overruns; the machine's own stalls (cyclictest beside it) account for up to $allowed"
  if ((overruns > allowed)); then
    # ROBSTRIDE_SOAK_OVERRUNS=report (.ci/run on a shared VM): a timing figure, reported, not asserted.
    [[ ${ROBSTRIDE_SOAK_OVERRUNS:-} == report ]] ||
      fail "$overruns slots were missed, more than the machine's stalls explain ($allowed): $stats"
    echo "REPORTED, not asserted: $overruns slots missed, more than the machine's stalls explain ($allowed)"
  fi
else
  ((overruns == 0)) || fail "slots were missed (run as root with cyclictest to tell the machine's stalls apart): $stats"
fi
[[ $stats =~ dropped\ 0\ failed\ 0 ]] || fail "frames were lost: $stats"
# Sent minus received is what was lost plus what was in flight when the line was written: a stall of
# the simulator's thread right then leaves several replies in flight. A lost reply stays lost, so it
# shows in every later line; the fewest unanswered of the last two lines is the loss bound.
unanswered=
while read -r line; do
  [[ $line =~ frames\ sent\ ([0-9]+)\ received\ ([0-9]+) ]] || fail "no frame counts in: $line"
  this=$((BASH_REMATCH[1] - BASH_REMATCH[2]))
  [[ -z $unanswered || $this -lt $unanswered ]] && unanswered=$this
done < <(grep "bus soak:" "$work/daemon.out" | tail -2)
((unanswered <= 5)) || fail "$unanswered frames got no reply, in each of the last two statistics lines: $stats"
echo "lost: nothing — $seconds s at 80 % bus load, RSS flat over the second half, every frame answered"
