#!/usr/bin/env bash
# robstrided's memory with BUSES x MOTORS on in-process simulated buses at 250 Hz: one JSON line
# with VmRSS, RssAnon (the process's own pages) and RssFile (mapped libraries, shared with other
# processes), read once every motor is configured. scripts/bench subtracts the simulators' share
# (loop_timing --sims-only) to give the daemon's without them.
set -euo pipefail
daemon=$1 buses=$2 motors=$3
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
{
  printf 'dds:\n  topic_prefix: rt/rss_%d/\nbuses:\n' "$$"
  for b in $(seq 1 "$buses"); do
    printf '  - name: b%d\n    interface: sim\n    motors:\n' "$b"
    for id in $(seq 1 "$motors"); do printf '      - {name: b%dm%d, id: %d, model: rs-00, rate_hz: 250}\n' "$b" "$id" "$id"; done
  done
} >"$work/rss.yaml"
"$daemon" --config "$work/rss.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  [[ $(grep -c "configure .*: ok" "$work/daemon.out") -ge $((buses * motors)) ]] && break
  sleep 0.05
done
sleep 2  # a few diagnostics and state periods: every lazily touched buffer is in use
kb() { awk -v key="$1:" '$1 == key { print $2 }' "/proc/$pid/status"; }
printf '{"buses": %d, "motors_per_bus": %d, "rss_kb": %d, "rss_anon_kb": %d, "rss_file_kb": %d}\n' \
  "$buses" "$motors" "$(kb VmRSS)" "$(kb RssAnon)" "$(kb RssFile)"
kill -TERM "$pid"
wait "$pid" || true
pid=
