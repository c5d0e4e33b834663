#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided and SIGHUP (systemctl reload): a changed limit reaches the running motor's bus
# and is confirmed, a change only a restart applies is named, and a broken file changes
# nothing. Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 source_dir=$2
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/daemon.out" >&2 || true; exit 1; }
wait_for() {  # wait_for PATTERN: until the daemon's log has a line matching PATTERN (-E)
  for _ in $(seq 1 400); do grep -Eq "$1" "$work/daemon.out" && return; sleep 0.05; done
  fail "the log never said '$1'"
}
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
write_config() {  # write_config VELOCITY_LIMIT RATE_HZ
  cat >"$work/robstrided.yaml" <<YAML
dds: {topic_prefix: rt/reload_test_$$/}
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, model: rs-00, rate_hz: $2, limits: {velocity: $1}}
YAML
}
write_config 10 100
"$daemon" --config "$work/robstrided.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
wait_for "configure shoulder \(arm:1\): ok"

write_config 4 200
kill -HUP "$pid"
wait_for "reload: shoulder: new limits, command_timeout_ms, on_timeout and damp_kd sent to its bus"
wait_for "set-limits shoulder \(arm:1\): ok"
wait_for "reload: not applied, needs a restart \(systemctl restart robstrided\): buses\[arm\]\.motors\[shoulder\]\.rate_hz"

echo "buses: [ {name: arm" >"$work/robstrided.yaml"
kill -HUP "$pid"
wait_for "reload: .*robstrided.yaml.*; nothing changed, the daemon runs on with the configuration it had"
kill -0 "$pid" || fail "the daemon died on a broken file"
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
pid=
[[ $status -eq 0 ]] || fail "daemon exited $status after SIGTERM"
echo "robstrided reload: limits applied live and confirmed, rate_hz named as needing a restart, a broken file ignored"
