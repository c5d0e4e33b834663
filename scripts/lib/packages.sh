# SPDX-License-Identifier: Apache-2.0
# Sourced by scripts: make sure the Debian packages listed in a file are installed.

package_installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

# ensure_packages FILE…: installs what is missing with apt-get when root; otherwise prints the
# exact command to run and exits 1. Nothing installed is ever removed. A line may name what
# else satisfies it: "PACKAGE command:NAME" (the command NAME: npm, which a NodeSource nodejs
# also brings) or "PACKAGE package:OTHER" (the installed package OTHER: a versioned Boost).
ensure_packages() {
  local missing=() pkg alternative
  for file in "$@"; do
    while read -r pkg alternative; do
      [[ -z "$pkg" || "$pkg" == \#* ]] && continue
      [[ $alternative == command:* ]] && command -v "${alternative#command:}" >/dev/null && continue
      [[ $alternative == package:* ]] && package_installed "${alternative#package:}" && continue
      package_installed "$pkg" || missing+=("$pkg")
    done <"$file"
  done
  ((${#missing[@]} == 0)) && return 0
  if [[ $(id -u) -ne 0 ]]; then
    echo "Missing Debian packages: ${missing[*]}" >&2
    echo "Install them with:  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
  echo "Installing missing Debian packages: ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
