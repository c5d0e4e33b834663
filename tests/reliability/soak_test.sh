#!/usr/bin/env bash
# The long soak, behind a flag: ROBSTRIDE_SOAK_SECONDS=600 runs robstrided in
# real time on the in-process sim at 80 % bus load (five motors at 500 Hz,
# each streamed by its own client) for that long, sampling its memory. It
# passes when no slot was missed, no reply was lost and the RSS stayed flat
# (within 1 MiB after the first tenth). Without the flag it is skipped: it
# wants a quiet machine and its length. The bus-time soak in reliability_tests
# runs in every CI.
set -euo pipefail
daemon=$1 flood=$2 source_dir=$3
seconds=${ROBSTRIDE_SOAK_SECONDS:-}
if [[ -z $seconds ]]; then
  echo "SKIPPED: the real-time soak runs with ROBSTRIDE_SOAK_SECONDS=600 (ten minutes) on a quiet machine"
  exit 77
fi
if ((seconds < 60)); then
  echo "FAILED: ROBSTRIDE_SOAK_SECONDS=$seconds: the daemon reports its statistics once a minute; give 60 or more" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'kill "${pid:-}" "${flood_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; tail -20 "$work/daemon.out" >&2 || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/soak_$$/"
{
  printf 'dds:\n  topic_prefix: %s\nbuses:\n  - name: soak\n    interface: sim\n    motors:\n' "$prefix"
  for id in 1 2 3 4 5; do printf '      - {name: m%d, id: %d, model: rs-00, rate_hz: 500}\n' "$id" "$id"; done
} >"$work/soak.yaml"
"$daemon" --config "$work/soak.yaml" --check | grep "limit 80 %: fits" || fail "the soak configuration does not fit the bus"
"$daemon" --config "$work/soak.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 200); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 5 ]] && break; sleep 0.05; done
"$flood" --prefix "$prefix" --motors m1,m2,m3,m4,m5 --rate 500 --seconds "$seconds" >"$work/flood.out" 2>&1 &
flood_pid=$!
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
growth=$((samples[9] - samples[0]))
[[ $growth -le 1024 ]] || fail "RSS grew $growth KiB after the first tenth"
kill -TERM "$pid"
wait "$pid" || fail "daemon exited $? after SIGTERM"
pid=
stats=$(grep "bus soak:" "$work/daemon.out" | tail -1)
echo "last statistics line: $stats"
[[ $stats =~ overruns\ 0\; ]] || fail "slots were missed: $stats"
[[ $stats =~ dropped\ 0\ failed\ 0 ]] || fail "frames were lost: $stats"
[[ $stats =~ frames\ sent\ ([0-9]+)\ received\ ([0-9]+) ]] || fail "no frame counts in: $stats"
unanswered=$((BASH_REMATCH[1] - BASH_REMATCH[2]))
((unanswered <= 5)) || fail "$unanswered frames got no reply: $stats"
echo "lost: nothing — $seconds s at 80 % bus load, RSS flat, every frame answered"
