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
  "$prefix/bin/robstrided" "$prefix/bin/robstridectl" "$prefix/bin/robstride-sim"
  "$prefix/lib/systemd/system/robstrided.service"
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
for f in robstrided robstridectl robstride-sim; do [[ -x "$root$prefix/bin/$f" ]] || fail "$f is not executable"; done
installed=$(cd "$root" && find . -type f | wc -l)
[[ $installed -eq 39 ]] || { (cd "$root" && find . -type f | sort); fail "$installed files installed, expected 39"; }
zcat "$root$prefix/share/man/man1/robstridectl.1.gz" | grep -q '^\.SH COMMANDS' || fail "the installed man page has no commands"

unit="$root$prefix/lib/systemd/system/robstrided.service"
grep -qx "ExecStart=$prefix/bin/robstrided --config $sysconfdir/robstrided/robstrided.yaml" "$unit" ||
  fail "the unit's ExecStart does not name the installed paths"
grep -qx "Type=notify" "$unit" || fail "the unit is not Type=notify"

echo "# edited on the robot" >>"$root$sysconfdir/robstrided/robstrided.yaml"
DESTDIR="$root" cmake --install "$build" >"$work/again.log"
grep -q "# edited on the robot" "$root$sysconfdir/robstrided/robstrided.yaml" || fail "a second install overwrote an edited config"
grep -q "Kept (edited?): $root$sysconfdir/robstrided/robstrided.yaml" "$work/again.log" || fail "the kept config was not said"

"$root$prefix/bin/robstrided" --check --config "$root$sysconfdir/robstrided/robstrided.yaml" >/dev/null ||
  fail "robstrided --check on the installed example config failed"
if command -v systemd-analyze >/dev/null; then
  # verify wants ExecStart's binary to exist: point it at the DESTDIR copy.
  sed "s|^ExecStart=$prefix/bin/|ExecStart=$root$prefix/bin/|" "$unit" >"$work/robstrided.service"
  systemd-analyze verify "$work/robstrided.service" >"$work/verify.log" 2>&1 || { cat "$work/verify.log"; fail "systemd-analyze verify"; }
  [[ ! -s "$work/verify.log" ]] || { cat "$work/verify.log"; fail "systemd-analyze verify reported something"; }
else
  echo "systemd-analyze not installed: the unit was not verified (CI verifies it)"
fi
echo "installed $installed files into a DESTDIR; the unit names them; an edited config survived a reinstall"
