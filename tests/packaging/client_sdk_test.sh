#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The C++ client SDK as a user gets it: `cmake --install BUILD --component dev` into a DESTDIR,
# tools/examples/client-project configured outside this tree with find_package(robstride_client)
# from that root only, built, and run against robstrided on config/sim.yaml. Conditions are
# polled; timeouts only end a failing run.
set -euo pipefail
build=$1 prefix=$2 daemon=$3 source_dir=$4 cmake=$5 generator=$6
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
root="$work/root"

DESTDIR="$root" "$cmake" --install "$build" --component dev >"$work/install.log" ||
  { cat "$work/install.log"; fail "cmake --install --component dev exited $?"; }
config=$(find "$root$prefix" -name robstride_client-config.cmake)
[[ -n $config ]] || fail "no robstride_client-config.cmake under $root$prefix"
[[ -f $root$prefix/include/robstride/client/daemon_client.hpp ]] || fail "daemon_client.hpp not installed"
[[ -f $root$prefix/include/robstride_msgs.h ]] || fail "the generated robstride_msgs.h not installed"
DESTDIR="$work/plain" "$cmake" --install "$build" >/dev/null
[[ ! -e $work/plain$prefix/include ]] || fail "the default install (and so the .deb) carries the SDK's headers"

"$cmake" -S "$source_dir/tools/examples/client-project" -B "$work/report" -G "$generator" \
  -DCMAKE_PREFIX_PATH="$root$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; fail "the example project does not configure against the installed SDK"; }
"$cmake" --build "$work/report" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "the example does not build"; }
if grep -q -- "$source_dir/lib\|$build" "$work/report/compile_commands.json"; then
  fail "the example compiled against the source or build tree, not the installed SDK"
fi
mkdir "$work/too-new"
printf 'cmake_minimum_required(VERSION 3.25)\nproject(too_new CXX)\nfind_package(robstride_client 99 REQUIRED)\n' \
  >"$work/too-new/CMakeLists.txt"
if "$cmake" -S "$work/too-new" -B "$work/too-new/build" -DCMAKE_PREFIX_PATH="$root$prefix" >"$work/too-new.log" 2>&1 ||
  ! grep -q "version" "$work/too-new.log"; then
  cat "$work/too-new.log"
  fail "find_package(robstride_client 99) did not refuse the installed version"
fi

source "$source_dir/tests/lib/sim_daemon.sh"
topic_prefix="rt/client_sdk_test_$$/"
start_sim_daemon "$daemon" "$topic_prefix"
"$work/report/motor_report" "$topic_prefix" 0 >"$work/report.out" 2>&1 ||
  { cat "$work/report.out" "$work/daemon.out"; fail "motor_report exited $?"; }
for motor in shoulder elbow wrist gripper; do
  grep -q "^sim_arm:[0-9] $motor " "$work/report.out" || { cat "$work/report.out"; fail "no line for $motor"; }
  grep -q "param get $motor: ok: loc_kp" "$work/report.out" || { cat "$work/report.out"; fail "no loc_kp of $motor"; }
done
grep -q '^{"bus":"sim_arm"' "$work/report.out" || { cat "$work/report.out"; fail "no JSON form of the bus"; }
kill -TERM "$pid"
wait "$pid" || fail "daemon exited $? after SIGTERM"
pid=
echo "client SDK: installed, found by find_package(robstride_client), built and run against robstrided"
