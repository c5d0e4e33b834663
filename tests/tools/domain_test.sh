#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One domain setting: robstrided --domain over its configuration, ROBSTRIDE_DOMAIN honoured by
# robstridectl, print_state and sine_client, a bad value refused with exit 2, and robstridectl's
# bash completion asking the daemon on the typed --domain and --prefix, then answering from its
# cache once no daemon does. Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 print_state=$3 sine_client=$4 source_dir=$5
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; tail -n 8 "$work/daemon.out" >&2 || true; exit 1; }
source "$source_dir/tests/lib/sim_daemon.sh"
prefix="rt/domain_test_$$/"
domain=$((100 + $$ % 100))  # not 0, the configuration's, and unlikely to be another test's
unset ROBSTRIDE_DOMAIN

start_sim_daemon "$daemon" "$prefix" --domain "$domain"
grep -q "DDS domain $domain, topics $prefix" "$work/daemon.out" || fail "the daemon does not run on --domain $domain"
"$daemon" --config "$work/sim.yaml" --domain "$domain" --check | grep -q "^DDS domain $domain, topics $prefix" ||
  fail "robstrided --check does not say the domain it would use"

status=0
"$ctl" --prefix "$prefix" --timeout 1 status >"$work/none.out" 2>&1 || status=$?
((status == 3)) || fail "robstridectl on domain 0 found a daemon started on $domain (exit $status)"
ROBSTRIDE_DOMAIN=$domain "$ctl" --prefix "$prefix" --timeout 20 status >"$work/status.out" ||
  fail "robstridectl with ROBSTRIDE_DOMAIN=$domain: $(cat "$work/status.out")"
grep -q "shoulder" "$work/status.out" || fail "robstridectl with ROBSTRIDE_DOMAIN shows no shoulder"
ROBSTRIDE_DOMAIN=0 "$ctl" --domain "$domain" --prefix "$prefix" --timeout 20 list >/dev/null ||
  fail "--domain does not win over ROBSTRIDE_DOMAIN"
ROBSTRIDE_DOMAIN=$domain "$print_state" 2 "$prefix" >"$work/print.out" || fail "print_state with ROBSTRIDE_DOMAIN"
ROBSTRIDE_DOMAIN=$domain "$sine_client" --prefix "$prefix" --motor shoulder --duration 0.5 >"$work/sine.out" 2>&1 ||
  fail "sine_client with ROBSTRIDE_DOMAIN: $(cat "$work/sine.out")"

# refused PROGRAM ARGS…: with ROBSTRIDE_DOMAIN=300 it exits 2 and names the value.
refused() {
  local status=0
  ROBSTRIDE_DOMAIN=300 "$@" >"$work/bad.out" 2>&1 || status=$?
  ((status == 2)) || fail "$(basename "$1") with ROBSTRIDE_DOMAIN=300 exited $status, not 2: $(cat "$work/bad.out")"
  grep -q "300" "$work/bad.out" || fail "$(basename "$1") does not name the bad value: $(cat "$work/bad.out")"
}
refused "$ctl" --prefix "$prefix" status
refused "$print_state" 1 "$prefix"
refused "$sine_client" --prefix "$prefix" --duration 0.1
refused "$daemon" --config "$work/sim.yaml" --check

# Completion: motor names from the daemon on the typed --domain and --prefix, then from the cache.
export XDG_CACHE_HOME="$work/cache" PATH="$(dirname "$ctl"):$PATH"
# shellcheck disable=SC1090
source <("$ctl" completion bash)
source "$source_dir/tests/lib/complete_words.sh"
offered=$(complete_words robstridectl --domain "$domain" --prefix "$prefix" enable s)
[[ $offered == *shoulder* ]] || fail "enable s<TAB> on the typed domain and prefix offers: '$offered'"
[[ $(complete_words robstridectl --domain 0 --prefix "$prefix" enable s) != *shoulder* ]] ||
  fail "completion on domain 0 offered the motors of domain $domain"
# Each place on the line offers its own: the motor first, then the parameter; a motor is a CAN id
# with --direct, so no daemon names are offered there.
offered=$(complete_words robstridectl --domain "$domain" --prefix "$prefix" param get s)
[[ $offered == *shoulder* ]] || fail "param get s<TAB> offers: '$offered'"
offered=$(complete_words robstridectl --domain "$domain" --prefix "$prefix" param get shoulder s)
[[ $offered == *spd_kp* && $offered != *shoulder* ]] || fail "param get shoulder s<TAB> offers: '$offered'"
offered=$(complete_words robstridectl --domain "$domain" --prefix "$prefix" --direct vcan0 enable s)
[[ $offered != *shoulder* ]] || fail "--direct vcan0 enable s<TAB> offers the daemon's motors: '$offered'"
kill -TERM "$pid"
wait "$pid" || fail "the daemon exited $? after SIGTERM"
offered=$(complete_words robstridectl --domain "$domain" --prefix "$prefix" enable s)
[[ $offered == *shoulder* ]] || fail "with the daemon gone, completion did not answer from its cache: '$offered'"
echo "domain: --domain and ROBSTRIDE_DOMAIN everywhere, bad values refused, completion on the typed domain"
