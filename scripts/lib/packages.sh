# SPDX-License-Identifier: Apache-2.0
# Sourced by scripts: make sure the Debian packages listed in a file are installed.

# ensure_packages FILE…: installs what is missing with apt-get when root;
# otherwise prints the exact command to run and exits 1. A line "PACKAGE command:NAME" is
# satisfied by the command NAME too (npm, which a NodeSource nodejs also brings).
ensure_packages() {
  local wanted=() missing=() pkg alternative
  for file in "$@"; do
    while read -r pkg alternative; do
      [[ -z "$pkg" || "$pkg" == \#* ]] && continue
      [[ $alternative == command:* ]] && command -v "${alternative#command:}" >/dev/null && continue
      wanted+=("$pkg")
    done <"$file"
  done
  for pkg in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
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
