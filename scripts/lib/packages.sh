# SPDX-License-Identifier: Apache-2.0
# Sourced by scripts: make sure the Debian packages listed in a file are installed.

# ensure_packages FILE…: installs what is missing with apt-get when root;
# otherwise prints the exact command to run and exits 1. A line "PACKAGE command:NAME" is
# satisfied by the command NAME too (npm, which a NodeSource nodejs also brings). A line
# "PACKAGE-" (apt-get's own syntax) names a package that must not be installed: one that
# conflicts with the list, removed in the same apt-get call.
ensure_packages() {
  local wanted=() missing=() unwanted=() pkg alternative
  for file in "$@"; do
    while read -r pkg alternative; do
      [[ -z "$pkg" || "$pkg" == \#* ]] && continue
      [[ $alternative == command:* ]] && command -v "${alternative#command:}" >/dev/null && continue
      wanted+=("$pkg")
    done <"$file"
  done
  for pkg in "${wanted[@]}"; do
    if [[ $pkg == *- ]]; then
      dpkg-query -W -f='${Status}' "${pkg%-}" 2>/dev/null | grep -q "install ok installed" && unwanted+=("$pkg")
    else
      dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
    fi
  done
  ((${#missing[@]} + ${#unwanted[@]} == 0)) && return 0
  if [[ $(id -u) -ne 0 ]]; then
    echo "Missing Debian packages: ${missing[*]}${unwanted[*]:+; in conflict with them: ${unwanted[*]%-}}" >&2
    echo "Install them with:  sudo apt-get install -y ${missing[*]} ${unwanted[*]}" >&2
    exit 1
  fi
  echo "Installing missing Debian packages: ${missing[*]}${unwanted[*]:+; removing, in conflict with them: ${unwanted[*]%-}}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" "${unwanted[@]}"
}
