#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided with DDS Security on, with a keystore this test makes, against
# every kind of client: each role does what it may and is refused the rest
# with a reason naming the role; a participant without an identity, one of
# another keystore's CA and one whose identity expired get nothing; a secured
# client and an unsecured daemon do not talk. Conditions are polled; timeouts
# only end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 sine_client=$3 print_state=$4 probe=$5 source_dir=$6
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/daemon.out" >&2 2>/dev/null || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/security_test_$$/"
ks=$work/ks
# Runs a command, keeps its output in $out and its exit code in $rc, never stops the test.
run() { set +e; out=$("$@" 2>&1); rc=$?; set -e; }
expect() { # CODE TEXT COMMAND...: exit code CODE and TEXT in the output
  local code=$1 text=$2; shift 2
  run "$@"
  [[ $rc -eq $code ]] || fail "$* exited $rc, not $code: $out"
  [[ -z $text ]] || grep -qF -- "$text" <<<"$out" || fail "$*: no '$text' in: $out"
}
ctl() { "$ctl" --prefix "$prefix" --keystore "$ks" "$@"; }

# The keystore: made by robstridectl, keys 0600, never overwritten.
"$ctl" security init "$ks" --prefix "$prefix" --days 20 >/dev/null  # the daemon warns of its end
for role in operator controller observer; do ctl security add "$role" --role "$role" >/dev/null; done
"$probe" expired "$ks" old-operator operator
"$probe" expired "$ks" old-daemon daemon
[[ $(stat -c %a "$ks/enclaves/operator/key.pem") == 600 ]] || fail "operator's key is not 0600"
[[ $(stat -c %a "$ks/private/ca.key.pem") == 600 ]] || fail "the CA key is not 0600"
expect 1 "never overwritten" "$ctl" security init "$ks"
expect 1 "never overwritten" ctl security add operator --role operator
"$ctl" security init "$work/foreign" >/dev/null
"$ctl" --keystore "$work/foreign" security add intruder --role operator >/dev/null

# The shipped config/secure.yaml (motors hip and knee), with this test's prefix, keystore and identity.
secure_config() { # IDENTITY FILE
  sed -e "s|topic_prefix: .*|topic_prefix: $prefix|" -e "s|keystore: /etc/robstrided/keystore|keystore: $ks|" \
    -e "s|identity: robstrided|identity: $1|" "$source_dir/config/secure.yaml" >"$2"
  grep -q "keystore: $ks" "$2" || fail "config/secure.yaml has no keystore to replace"
}
secure_config robstrided "$work/secure.yaml"
secure_config old-daemon "$work/expired.yaml"
expect 0 "DDS Security: on, identity robstrided" "$daemon" --config "$work/secure.yaml" --check
expect 1 "expired on" "$daemon" --config "$work/expired.yaml" --check
expect 1 "expired on" "$daemon" --config "$work/expired.yaml"
sed "s|keystore: $ks|keystore: $work/nowhere|" "$work/secure.yaml" >"$work/nowhere.yaml"
expect 1 "has no identity robstrided" "$daemon" --config "$work/nowhere.yaml" --check
secure_config operator "$work/operator.yaml"
expect 1 "has role operator, not daemon" "$daemon" --config "$work/operator.yaml" --check
expect 1 "with dds.security on, the domain is from 0 to 230" "$daemon" --config "$work/secure.yaml" --domain 231 --check

"$daemon" --config "$work/secure.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 2 ]] && break; sleep 0.05; done
grep -q "DDS Security on as robstrided" "$work/daemon.out" || fail "the daemon does not say it runs secured"
grep -Eq "identity robstrided expires on .* in (19|20) day" "$work/daemon.out" || fail "no warning of the identity's end"

# An observer reads state; DDS refuses its command writer; the daemon refuses all but an e-stop.
expect 0 "hip" ctl --identity observer status
expect 10 "Not Allowed By Security" "$probe" command "$ks" observer "$prefix"
expect 0 "command writer created" "$probe" command "$ks" controller "$prefix"
expect 2 "observer (observer) may not publish commands" "$sine_client" --prefix "$prefix" --motor hip --keystore "$ks" \
  --identity observer
expect 1 "role observer may send only an e-stop" ctl --identity observer enable hip
# Nor may it, or an operator, write requests outside its own partition: access control refuses the writer.
expect 10 "writer refused" "$probe" request "$ks" observer robstride.operator.operator estop-release hip "$prefix"
expect 10 "writer refused" "$probe" request "$ks" operator "" enable hip "$prefix"
expect 0 "" "$probe" request "$ks" observer robstride.observer.observer estop hip "$prefix"
grep -q "identity observer (observer)" "$work/daemon.out" || fail "the audit does not name the observer"

# A controller cannot release the observer's e-stop, zero or store; an operator can.
expect 1 "role controller may not send an e-stop release" ctl --identity controller estop --release
expect 0 "e-stop released" ctl --identity operator estop --release
expect 1 "role controller may not send 'zero'" ctl --identity controller zero hip --confirm
expect 1 "role controller may not send 'param set' with store" ctl --identity controller param set hip loc_kp 20 --store
expect 0 "" ctl --identity operator param set hip loc_kp 20 --store
expect 0 "" ctl --identity operator zero hip --confirm

# A controller drives a motor (enable, MIT setpoints, disable), and may e-stop.
expect 0 "disable hip: ok" "$sine_client" --prefix "$prefix" --motor hip --keystore "$ks" --identity controller --duration 1
grep -q "^enable hip: ok" <<<"$out" || fail "sine_client as controller did not enable: $out"
expect 0 "e-stop set" ctl --identity controller estop
expect 0 "e-stop released" ctl --identity operator estop --release

# print_state, secured through the standard Cyclone configuration.
secured_uri="$CYCLONEDDS_URI,$(ctl security xml observer)"
CYCLONEDDS_URI=$secured_uri "$print_state" 3 "$prefix" >"$work/state.out" || fail "secured print_state exited $?"
grep -q " hip id " "$work/state.out" || fail "secured print_state saw no hip"

# Without an identity, with a foreign CA's, or with an expired one: nothing.
expect 3 "matched 0 state writer(s), 0 request reader(s), 0 command reader(s); 0 state sample(s)" \
  "$probe" clear "$prefix" 3
if grep -q "security_probe_clear" "$work/daemon.out"; then fail "an unauthenticated request reached the daemon"; fi
expect 3 "no robstrided answered" "$ctl" --prefix "$prefix" --timeout 3 estop --release
expect 3 "no robstrided answered" "$ctl" --prefix "$prefix" --keystore "$work/foreign" --identity intruder --timeout 3 \
  estop --release
expect 2 "expired on" ctl --identity old-operator estop --release

kill -TERM "$pid"
wait "$pid" || fail "the secured daemon exited $? after SIGTERM"
pid=

# A secured client and an unsecured daemon do not talk; unsecured clients still do.
sed "s|topic_prefix: .*|topic_prefix: $prefix|" "$source_dir/config/sim.yaml" >"$work/clear.yaml"
"$daemon" --config "$work/clear.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] && break; sleep 0.05; done
expect 3 "no robstrided answered" ctl --identity operator --timeout 3 status
expect 0 "shoulder" "$ctl" --prefix "$prefix" status
kill -TERM "$pid"
wait "$pid" || fail "the unsecured daemon exited $? after SIGTERM"
pid=
echo "security: every role held to its permissions; no identity, a foreign CA or an expired one got nothing"
