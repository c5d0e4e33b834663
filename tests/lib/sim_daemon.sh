# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Sourced: robstrided on config/sim.yaml (four simulated motors) under a topic prefix of the
# test's own, so that tests running side by side do not meet. Needs $source_dir, $work and fail().
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"

# start_sim_daemon DAEMON PREFIX [ARGS…]: starts it with ARGS, its log in $work/daemon.out and its
# pid in $pid, and waits until its four motors are configured (polled; the timeout only ends a
# failing run).
start_sim_daemon() {
  local daemon=$1 prefix=$2
  shift 2
  sed "s|topic_prefix: .*|topic_prefix: $prefix|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
  grep -q "topic_prefix: $prefix" "$work/sim.yaml" || fail "config/sim.yaml has no dds.topic_prefix to replace"
  "$daemon" --config "$work/sim.yaml" "$@" >"$work/daemon.out" 2>&1 &
  pid=$!
  for _ in $(seq 1 400); do
    [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] && return 0
    sleep 0.05
  done
  fail "robstrided on config/sim.yaml did not configure its four motors: $(tail -5 "$work/daemon.out")"
}
