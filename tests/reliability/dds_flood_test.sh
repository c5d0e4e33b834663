#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided on the in-process sim under a DDS flood: 10 000 commands/s from
# three clients and an operator asking meanwhile (dds_flood says what
# it sent and what was lost); the daemon's memory before and after, and a
# clean SIGTERM that stops every motor.
set -euo pipefail
daemon=$1 flood=$2 source_dir=$3
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; grep -v "param get .*: ok" "$work/daemon.out" | tail -40 >&2 || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/dds_flood_$$/"
cat >"$work/flood.yaml" <<YAML
dds:
  topic_prefix: $prefix
buses:
  - name: sim_arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, model: rs-03, rate_hz: 500}
      - {name: elbow, id: 2, model: rs-02, rate_hz: 500}
      - {name: wrist, id: 3, model: rs-00, rate_hz: 500}
YAML
rss_kib() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status"; }

"$daemon" --config "$work/flood.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 200); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 3 ]] && break; sleep 0.05; done
[[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 3 ]] || fail "the motors were not configured"
rss_before=$(rss_kib "$pid")
"$flood" --prefix "$prefix" --motors shoulder,elbow,wrist --rate 3334 --seconds 3 || fail "dds_flood reported a loss"
rss_after=$(rss_kib "$pid")
echo "robstrided RSS: $rss_before KiB before the flood, $rss_after KiB after"
# Every per-client table, queue and history is bounded: a flood may warm caches, never grow them far.
(( rss_after < rss_before * 2 + 32768 )) || fail "RSS grew from $rss_before to $rss_after KiB under the flood"
echo "motors that dropped out while enabled (a starved machine): $(grep -cE "enabled -> (offline|disabled)" "$work/daemon.out" || true)"
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
pid=
[[ $status -eq 0 ]] || fail "daemon exited $status after SIGTERM"
grep -q "stopped 3 of 3 motor(s)" "$work/daemon.out" || fail "not every motor confirmed stopped"
