#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CI, as root: builds the .deb from the build directory, runs lintian on it, inspects it with
# dpkg-deb (contents, Depends, conffiles, maintainer scripts), installs it on this machine,
# checks the installed daemon, unit and user, and purges it.
set -euo pipefail
build=$1
fail() { echo "FAILED: $*" >&2; exit 1; }
# cpack packs what the build tree holds: bring it up to date first (a reconfigured maintainer
# regenerates the changelog only in a build).
cmake --build "$build" >/dev/null || fail "the build before cpack"
(cd "$build" && cpack -G DEB >cpack.log) || { cat "$build/cpack.log"; fail "cpack"; }
deb=$(realpath "$build"/robstrided_*_amd64.deb)

# The Maintainer is the one the build was given, and the changelog is signed by the same.
maintainer=$(dpkg-deb --field "$deb" Maintainer)
expected=$(sed -n 's/^ROBSTRIDE_MAINTAINER:STRING=//p' "$build/CMakeCache.txt")
[[ -n $expected && $maintainer == "$expected" ]] || fail "Maintainer '$maintainer', the build was given '$expected'"
dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/share/doc/robstrided/changelog.gz | gunzip | grep -qF " -- $maintainer  " ||
  fail "the changelog is not signed by the Maintainer $maintainer"

control=$(dpkg-deb --field "$deb" Depends)
for dependency in adduser libddsc0debian libssl3 libyaml-cpp0.7 libsystemd0 libspdlog1.10-fmt9 libfmt9 libstdc++6; do
  [[ ", $control," == *", $dependency"[\ ,]* ]] || fail "Depends lacks $dependency: $control"
done
contents=$(dpkg-deb --contents "$deb" | awk '{print $6}')
for path in ./usr/bin/robstrided ./usr/bin/robstridectl ./usr/bin/robstride-sim \
  ./usr/lib/systemd/system/robstrided.service ./etc/robstrided/robstrided.yaml ./etc/robstrided/cyclonedds.xml \
  ./usr/share/robstrided/idl/robstride_msgs.idl ./usr/share/robstrided/ros2/robstride_msgs/package.xml \
  ./usr/share/robstrided/examples/secure.yaml ./usr/share/doc/robstrided/security.md \
  ./usr/share/doc/robstrided/bring-up.md ./usr/share/doc/robstrided/safety.md \
  ./usr/share/doc/robstrided/examples/web_client.py \
  ./etc/robstrided/fastdds-loopback.xml ./usr/share/doc/robstrided/copyright ./usr/share/doc/robstrided/changelog.gz \
  ./usr/share/man/man1/robstridectl.1.gz ./usr/share/man/man8/robstrided.8.gz \
  ./usr/share/bash-completion/completions/robstridectl ./usr/bin/robstride-web \
  ./usr/lib/systemd/system/robstride-web.service ./usr/share/robstrided/web/index.html \
  ./usr/share/robstrided/web/vendor/uPlot.iife.min.js ./usr/share/man/man1/robstride-web.1.gz \
  ./usr/share/robstrided/foxglove-layout.json; do
  grep -qx -- "$path" <<<"$contents" || fail "the .deb lacks $path"
done
recommends=$(dpkg-deb --field "$deb" Recommends)
[[ ", $recommends," == *", python3-websockets,"* ]] || fail "Recommends lacks python3-websockets (the example client): $recommends"

# lintian, its informational tags included: no error, no warning, and the hardening flags
# (bindnow, fortify, stack protector, relro, PIE) on every binary.
lintian --display-info "$deb" >"$build/lintian.log" 2>&1 || true
grep -E "^[EW]: |hardening-no-" "$build/lintian.log" && fail "lintian (all of it in $build/lintian.log)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dpkg-deb --control "$deb" "$work/control"

# prerm under a running systemd (a private /run with /run/systemd/system) with
# deb-systemd-invoke recording its calls: a removal stops the gateway, then the daemon; an
# upgrade stops nothing (the motors keep running until someone restarts robstrided).
mkdir "$work/stub"
printf '#!/bin/sh\necho "$*" >>"%s/invoked"\n' "$work" >"$work/stub/deb-systemd-invoke"
chmod +x "$work/stub/deb-systemd-invoke"
for action in upgrade remove; do
  unshare --mount sh -c 'mount -t tmpfs tmpfs /run && mkdir -p /run/systemd/system && PATH="$1:$PATH" sh "$2" "$3"' \
    prerm "$work/stub" "$work/control/prerm" "$action" || fail "prerm $action exited $?"
  [[ $action != upgrade || ! -e "$work/invoked" ]] || fail "prerm upgrade stopped services: $(cat "$work/invoked")"
done
[[ $(cat "$work/invoked") == $'stop robstride-web.service\nstop robstrided.service' ]] ||
  fail "prerm remove invoked: $(cat "$work/invoked"); expected the gateway stopped, then the daemon"
diff <(sort "$work/control/conffiles") \
  <(printf '/etc/robstrided/cyclonedds.xml\n/etc/robstrided/fastdds-loopback.xml\n/etc/robstrided/robstrided.yaml\n') ||
  fail "conffiles"
grep -q "adduser --system" "$work/control/postinst" || fail "postinst does not create the user"

DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "$deb" >"$work/apt.log" 2>&1 ||
  { cat "$work/apt.log"; fail "the .deb did not install"; }
getent passwd robstrided >/dev/null || fail "no robstrided user after install"
[[ $(stat -c '%a %U:%G' /etc/robstrided/web-token) == "640 root:robstrided" ]] ||
  fail "robstride-web's token: $(stat -c '%a %U:%G' /etc/robstrided/web-token), expected 640 root:robstrided"
/usr/bin/robstrided --check --config /etc/robstrided/robstrided.yaml >/dev/null || fail "--check on the installed config"
# The installed binaries find Cyclone's security plugins (by the full path found at build time):
# a keystore, the secure example on it, an operator's release and a controller's refused one.
/usr/bin/robstridectl security init "$work/ks" >/dev/null || fail "installed robstridectl security init"
/usr/bin/robstridectl --keystore "$work/ks" security add operator --role operator >/dev/null
/usr/bin/robstridectl --keystore "$work/ks" security add arm --role controller >/dev/null
sed -e "s|keystore: /etc/robstrided/keystore|keystore: $work/ks|" -e "s|topic_prefix: .*|topic_prefix: rt/deb_check_$$/|" \
  /usr/share/robstrided/examples/secure.yaml >"$work/secure.yaml"
# No CYCLONEDDS_URI: the installed daemon and CLI use /etc/robstrided/cyclonedds.xml by themselves.
unset CYCLONEDDS_URI
/usr/bin/robstrided --config "$work/secure.yaml" >"$work/daemon.log" 2>&1 &
daemon=$!
trap 'kill "$daemon" 2>/dev/null || true; rm -rf "$work"' EXIT
ctl=(/usr/bin/robstridectl --keystore "$work/ks" --prefix "rt/deb_check_$$/" --timeout 30)
"${ctl[@]}" --identity operator estop --release >/dev/null || { cat "$work/daemon.log"; fail "installed, secured release"; }
if "${ctl[@]}" --identity arm estop --release 2>"$work/refused.log"; then fail "a controller released the e-stop"; fi
grep -q "role controller" "$work/refused.log" || { cat "$work/refused.log"; fail "the refusal names no role"; }
grep -q "CYCLONEDDS_URI was not set: using /etc/robstrided/cyclonedds.xml" "$work/daemon.log" ||
  { cat "$work/daemon.log"; fail "the installed daemon did not say which DDS configuration it uses"; }
kill -TERM "$daemon"
wait "$daemon" || fail "the installed secured daemon exited $? after SIGTERM"
systemd-analyze verify /usr/lib/systemd/system/robstrided.service >"$work/verify.log" 2>&1 ||
  { cat "$work/verify.log"; fail "systemd-analyze verify"; }
[[ ! -s "$work/verify.log" ]] || { cat "$work/verify.log"; fail "systemd-analyze verify reported something"; }

# Enabled as an operator would, then purged: nothing of it is left to start at boot.
systemctl enable robstrided.service robstride-web.service >"$work/enable.log" 2>&1 ||
  { cat "$work/enable.log"; fail "systemctl enable on the installed units"; }
DEBIAN_FRONTEND=noninteractive apt-get purge -y robstrided >"$work/purge.log" 2>&1 ||
  { cat "$work/purge.log"; fail "apt-get purge robstrided"; }
for left in /usr/bin/robstrided /etc/robstrided/web-token /etc/systemd/system/multi-user.target.wants/robstrided.service \
  /etc/systemd/system/multi-user.target.wants/robstride-web.service; do
  [[ ! -e $left && ! -L $left ]] || fail "left after purge: $left"
done
echo "$(basename "$deb"): lintian clean and hardened; Depends, Recommends, contents, conffiles checked; prerm stops both services on removal only; installed; robstrided --check passed on /etc/robstrided/robstrided.yaml; without CYCLONEDDS_URI, a secured release by an operator worked and a controller's was refused; the unit verifies; enabled, then purged without a trace"
