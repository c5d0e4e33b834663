#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The bus lock lives in /run/robstrided for every installed binary: the tests'
# ROBSTRIDE_TEST_LOCK_DIR moves it only for a binary run from its build tree.
# A lock held in the test directory stops the build-tree robstridectl, and the
# same binary copied out of the tree ignores it.
set -euo pipefail
ctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
mkdir "$work/locks" "$work/installed"
# This shell holds the lock, as a stray `flock` would.
exec 9>"$work/locks/robstride-none0.lock"
flock -n 9 || fail "could not take the test lock"

status=0
ROBSTRIDE_TEST_LOCK_DIR="$work/locks" "$ctl" --direct robstride-none0 param get 1 loc_kp >"$work/tree.out" 2>&1 || status=$?
[[ $status -eq 3 ]] && grep -q "is owned by .*(PID $$" "$work/tree.out" ||
  fail "the build-tree binary did not see the test lock (exit $status): $(cat "$work/tree.out")"

cp "$ctl" "$work/installed/robstridectl"
status=0
ROBSTRIDE_TEST_LOCK_DIR="$work/locks" "$work/installed/robstridectl" --direct robstride-none0 param get 1 loc_kp \
  >"$work/installed.out" 2>&1 || status=$?
grep -q "owned by" "$work/installed.out" && fail "a binary outside the build tree used ROBSTRIDE_TEST_LOCK_DIR"
grep -q "/run/robstrided\|robstride-none0" "$work/installed.out" ||
  fail "the copied binary said something unexpected (exit $status): $(cat "$work/installed.out")"
echo "ROBSTRIDE_TEST_LOCK_DIR moved the lock for the build-tree binary only"
