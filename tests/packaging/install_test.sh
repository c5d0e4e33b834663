#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# cmake --install into a DESTDIR, checked file by file: binaries, the unit naming the
# installed paths, the example configs (an edited one kept on a second install), the IDL
# and the ROS 2 package sources; and systemd-analyze verify on the installed unit.
set -euo pipefail
build=$1 prefix=$2 sysconfdir=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
root="$work/root"
DESTDIR="$root" cmake --install "$build" >"$work/install.log"

expected=(
  "$prefix/bin/robstrided" "$prefix/bin/robstridectl" "$prefix/bin/robstride-sim" "$prefix/bin/robstride-web"
  "$prefix/lib/systemd/system/robstrided.service" "$prefix/lib/systemd/system/robstride-web.service"
  "$prefix/share/robstrided/web/index.html" "$prefix/share/robstrided/web/dashboard.js"
  "$prefix/share/robstrided/web/dashboard.css" "$prefix/share/robstrided/web/plots.js"
  "$prefix/share/robstrided/web/vendor/uPlot.iife.min.js"
  "$prefix/share/robstrided/web/vendor/uPlot.min.css" "$prefix/share/robstrided/web/vendor/uPlot.LICENSE"
  "$prefix/share/robstrided/foxglove-layout.json"
  "$prefix/share/doc/robstrided/examples/web_client.py" "$prefix/share/doc/robstrided/web.md"
  "$prefix/share/doc/robstrided/bring-up.md" "$prefix/share/doc/robstrided/safety.md"
  "$prefix/share/lintian/overrides/robstrided"
  "$prefix/share/man/man1/robstride-web.1.gz"
  "$sysconfdir/robstrided/robstrided.yaml" "$sysconfdir/robstrided/cyclonedds.xml"
  "$prefix/share/robstrided/idl/robstride_msgs.idl"
  "$prefix/share/robstrided/ros2/robstride_msgs/package.xml"
  "$prefix/share/robstrided/ros2/robstride_msgs/CMakeLists.txt"
  "$prefix/share/robstrided/ros2/robstride_msgs/msg/BusState.msg"
  "$prefix/share/robstrided/examples/80-can.network" "$prefix/share/robstrided/examples/sim.yaml"
  "$prefix/share/robstrided/examples/secure.yaml"
  "$prefix/share/doc/robstrided/README.md" "$prefix/share/doc/robstrided/security.md"
  "$prefix/share/doc/robstrided/copyright" "$prefix/share/doc/robstrided/changelog.gz"
  "$sysconfdir/robstrided/fastdds-loopback.xml" "$prefix/share/robstrided/examples/fastdds-loopback.xml"
  "$prefix/share/man/man1/robstridectl.1.gz" "$prefix/share/man/man1/robstride-sim.1.gz"
  "$prefix/share/man/man8/robstrided.8.gz" "$prefix/share/bash-completion/completions/robstridectl"
)
for f in "${expected[@]}"; do [[ -f "$root$f" ]] || fail "not installed: $f"; done
for f in robstrided robstridectl robstride-sim robstride-web; do [[ -x "$root$prefix/bin/$f" ]] || fail "$f is not executable"; done
installed=$(cd "$root" && find . -type f | wc -l)
[[ $installed -eq 55 ]] || { (cd "$root" && find . -type f | sort); fail "$installed files installed, expected 55"; }
# Only programs are executable: the example client is read and run with python3.
executables=$(cd "$root" && find . -type f -perm -u+x | LC_ALL=C sort | tr '\n' ' ')
programs=$(printf ".$prefix/bin/%s " robstride-sim robstride-web robstridectl robstrided)
[[ $executables == "$programs" ]] || fail "executable files installed: $executables; expected only $programs"
zcat "$root$prefix/share/man/man1/robstridectl.1.gz" | grep -q '^\.SH COMMANDS' || fail "the installed man page has no commands"

unit="$root$prefix/lib/systemd/system/robstrided.service"
grep -qx "ExecStart=$prefix/bin/robstrided --config $sysconfdir/robstrided/robstrided.yaml" "$unit" ||
  fail "the unit's ExecStart does not name the installed paths"
grep -qx "Type=notify" "$unit" || fail "the unit is not Type=notify"
web_unit="$root$prefix/lib/systemd/system/robstride-web.service"
grep -qx "ExecStart=$prefix/bin/robstride-web --listen 127.0.0.1:8080 --token-file $sysconfdir/robstrided/web-token \\\\" \
  "$web_unit" || fail "robstride-web's unit does not name the installed paths, on loopback"
grep -qx "  --recordings /var/lib/robstride-web/recordings" "$web_unit" && grep -qx "StateDirectory=robstride-web robstride-web/recordings" "$web_unit" ||
  fail "robstride-web's unit does not record into its state directory"
grep -qx "PartOf=robstrided.service" "$web_unit" || fail "robstride-web's unit is not stopped and restarted with robstrided"
# The installed gateway serves the installed dashboard (BINDIR/../share/robstrided/web).
"$root$prefix/bin/robstride-web" --listen 127.0.0.1:0 --prefix "rt/install_test_$$/" >"$work/web.out" 2>&1 &
web_pid=$!
for _ in $(seq 1 400); do grep -q "serving http" "$work/web.out" && break; sleep 0.05; done
kill "$web_pid" 2>/dev/null || true
wait "$web_pid" 2>/dev/null || true
grep -q "serving http://127.0.0.1:[0-9]*/ (loopback only); writes off" "$work/web.out" ||
  fail "the installed robstride-web did not serve: $(cat "$work/web.out")"

echo "# edited on the robot" >>"$root$sysconfdir/robstrided/robstrided.yaml"
DESTDIR="$root" cmake --install "$build" >"$work/again.log"
grep -q "# edited on the robot" "$root$sysconfdir/robstrided/robstrided.yaml" || fail "a second install overwrote an edited config"
grep -q "Kept (edited?): $root$sysconfdir/robstrided/robstrided.yaml" "$work/again.log" || fail "the kept config was not said"

"$root$prefix/bin/robstrided" --check --config "$root$sysconfdir/robstrided/robstrided.yaml" >/dev/null ||
  fail "robstrided --check on the installed example config failed"
if command -v systemd-analyze >/dev/null; then
  # verify wants ExecStart's binary to exist: point it at the DESTDIR copy.
  for u in "$unit" "$web_unit"; do
    sed "s|^ExecStart=$prefix/bin/|ExecStart=$root$prefix/bin/|" "$u" >"$work/$(basename "$u")"
    systemd-analyze verify "$work/$(basename "$u")" >"$work/verify.log" 2>&1 ||
      { cat "$work/verify.log"; fail "systemd-analyze verify $(basename "$u")"; }
    [[ ! -s "$work/verify.log" ]] || { cat "$work/verify.log"; fail "systemd-analyze verify $(basename "$u") reported something"; }
  done
else
  echo "systemd-analyze not installed: the unit was not verified (CI verifies it)"
fi
echo "installed $installed files into a DESTDIR; the unit names them; an edited config survived a reinstall"
