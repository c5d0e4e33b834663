#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstride-web on a DDS-Security domain: the gateway joins with its own identity, and the daemon
# applies that identity's role to what the gateway asks, whatever the web client's token allows.
# Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 web=$2 ctl=$3 source_dir=$4
python=/usr/bin/python3
work=$(mktemp -d)
cleanup() {
  for p in ${web_pid:-} ${pid:-}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/web.out" "$work/daemon.out" >&2 2>/dev/null || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
prefix="rt/web_secure_test_$$/"
ks=$work/ks
"$ctl" security init "$ks" --prefix "$prefix" >/dev/null
for role in operator observer; do "$ctl" --keystore "$ks" security add "web-$role" --role "$role" >/dev/null; done
sed -e "s|topic_prefix: .*|topic_prefix: $prefix|" -e "s|keystore: /etc/robstrided/keystore|keystore: $ks|" \
  "$source_dir/config/secure.yaml" >"$work/secure.yaml"
"$daemon" --config "$work/secure.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 2 ]] && break; sleep 0.05; done
head -c 24 /dev/urandom | base64 >"$work/token"
chmod 600 "$work/token"

gateway() { # ROLE: robstride-web as identity web-ROLE; sets $url
  "$web" --listen 127.0.0.1:0 --token-file "$work/token" --prefix "$prefix" --keystore "$ks" --identity "web-$1" \
    >"$work/web.out" 2>&1 &
  web_pid=$!
  for _ in $(seq 1 400); do grep -q "serving http" "$work/web.out" && break; sleep 0.05; done
  grep -q "as identity web-$1" "$work/web.out" || fail "robstride-web does not say it joined as web-$1"
  url=$(grep -o "http://127.0.0.1:[0-9]*/" "$work/web.out" | head -n 1)
}
client() { "$python" "$source_dir/tools/examples/web_client.py" --url "${url/http/ws}ws" --token-file "$work/token" "$@"; }
stop_gateway() { kill "$web_pid"; wait "$web_pid" 2>/dev/null || true; }

# As an observer the token is not enough: the daemon refuses with the role's reason.
gateway observer
client status >"$work/status.out" || fail "an observer gateway cannot read the state: $(cat "$work/status.out")"
grep -q "^hip " "$work/status.out" || fail "an observer gateway's status has no hip: $(cat "$work/status.out")"
status=0
client enable hip >"$work/enable.out" 2>&1 || status=$?
[[ $status -eq 1 ]] && grep -q "role observer may send only an e-stop" "$work/enable.out" ||
  fail "enable through an observer gateway exited $status: $(cat "$work/enable.out")"
stop_gateway

# As an operator it may.
gateway operator
out=$(client enable hip) || fail "enable through an operator gateway exited $?: $out"
[[ $out == "enable hip: ok" ]] || fail "enable through an operator gateway: $out"
out=$(client disable hip) || fail "disable through an operator gateway exited $?: $out"
grep -q "audit: enable hip asked by client 'robstride-web-" "$work/daemon.out" ||
  fail "the daemon's audit trail does not name robstride-web"
echo "robstride-web with DDS Security: the gateway's role decides"
