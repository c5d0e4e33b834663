#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstridectl record --format mcap against robstrided on config/sim.yaml, read back by readers
# independent of the project (read_recording.cjs: @mcap/core, the ROS 2 CDR decoder) and compared
# with the CSV robstridectl records of the same seconds; --topics, the size limit, Ctrl-C and the
# refusals. Without node or the npm packages it skips (exit 77) unless ROBSTRIDE_REQUIRE_NODE=1.
# Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 source_dir=$3 node_modules=$4
here=$source_dir/tests/tools
source "$source_dir/tests/node/need_node.sh"
need_node "$node_modules"
work=$(mktemp -d)
cleanup() {
  for p in ${record_pid:-} ${csv_pid:-} ${pid:-}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  echo "--- robstrided:" >&2; tail -n 20 "$work/daemon.out" >&2 || true
  exit 1
}
read_recording() { NODE_PATH=$node_modules node "$here/read_recording.cjs" "$1"; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/mcap_test_$$/"
sed "s|topic_prefix: .*|topic_prefix: $prefix|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
"$daemon" --config "$work/sim.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] && break; sleep 0.05; done
[[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] || fail "the daemon did not configure its 4 motors"
ctl=("$ctl" --prefix "$prefix" --timeout 20)

# The same seconds twice: CSV through robstridectl's typed reader, MCAP as the samples came.
"${ctl[@]}" record -o "$work/run.csv" --duration 3 >"$work/csv.out" 2>&1 &
csv_pid=$!
"${ctl[@]}" record --format mcap -o "$work/run.mcap" --duration 3 >"$work/mcap.out" 2>&1 ||
  fail "record --format mcap exited $?: $(cat "$work/mcap.out")"
wait "$csv_pid" || fail "record (csv) beside it exited $?: $(cat "$work/csv.out")"
csv_pid=
grep -Eq "^[0-9]+ state, [0-9]+ events, [0-9]+ diagnostics, [0-9]+ parameters written to $work/run.mcap \([0-9.]+ KiB\)$" \
  "$work/mcap.out" || fail "record --format mcap said: $(cat "$work/mcap.out")"
read_recording "$work/run.mcap" >"$work/run.json" || fail "the independent reader refused the recording"
/usr/bin/python3 "$here/check_recording.py" "$work/run.json" "$prefix" "$work/run.csv" || fail "the recording's content"

# --topics state and a 64 KiB limit: the recording stops before the file passes it, and is whole.
"${ctl[@]}" record --format mcap --topics state --max-mib 0.0625 -o "$work/small.mcap" --duration 120 \
  >"$work/small.out" 2>&1 || fail "the size-limited recording exited $?: $(cat "$work/small.out")"
grep -q "stopped at the size limit (--max-mib 0.0625)" "$work/small.out" || fail "size limit: $(cat "$work/small.out")"
size=$(stat -c %s "$work/small.mcap")
((size <= 65536 && size > 32768)) || fail "the 64 KiB recording is $size bytes"
read_recording "$work/small.mcap" >"$work/small.json" || fail "the independent reader refused the limited recording"
/usr/bin/python3 -c "
import json, sys
got = json.load(open(sys.argv[1]))
topics = [c['topic'] for c in got['channels']]
assert topics == ['/${prefix#rt/}state'], topics
assert got['statistics']['messageCount'] == got['read'][topics[0]] > 10, got['read']
" "$work/small.json" || fail "the limited recording holds other topics or lost messages"

# Ctrl-C in the middle: the file is closed properly, its index and summary there.
"${ctl[@]}" record --format mcap -o "$work/int.mcap" --duration 600 >"$work/int.out" 2>&1 &
record_pid=$!
for _ in $(seq 1 400); do (($(stat -c %s "$work/int.mcap" 2>/dev/null || echo 0) > 20000)) && break; sleep 0.05; done
kill -INT "$record_pid"
status=0; wait "$record_pid" || status=$?
record_pid=
[[ $status -eq 130 ]] && grep -q "interrupted (SIGINT)" "$work/int.out" ||
  fail "the interrupted recording exited $status: $(cat "$work/int.out")"
read_recording "$work/int.mcap" >"$work/int.json" || fail "the interrupted recording is not a whole MCAP file"

# Refusals, with nothing recorded.
status=0; "${ctl[@]}" record --format mcap shoulder -o "$work/x.mcap" --duration 1 2>"$work/err" || status=$?
[[ $status -eq 2 ]] && grep -q "keeps whole topics" "$work/err" || fail "motor names with mcap: $status $(cat "$work/err")"
status=0; "${ctl[@]}" record --format mcap -o - --duration 1 2>"$work/err" || status=$?
[[ $status -eq 2 ]] && grep -q "needs a file" "$work/err" || fail "mcap to standard output: $status $(cat "$work/err")"
status=0; "${ctl[@]}" record --format mcap --topics state,commands -o "$work/x.mcap" --duration 1 2>"$work/err" ||
  status=$?
[[ $status -eq 2 ]] || fail "an unknown topic exited $status: $(cat "$work/err")"
echo "record --format mcap: read back whole by @mcap/core and the ROS 2 CDR decoder, equal to the CSV"
