// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string_view>

namespace robstridectl {

// Motor names for the bash completion (and --direct's interfaces): asked of the daemon on the domain and prefix typed
// so far (and the identity, for a secured one), half a second at most, and kept per domain and prefix in
// ~/.cache/robstridectl; the cache answers at once for 10 s, and whenever no daemon does.
inline constexpr std::string_view kCompletionMotorLister = "_robstridectl_motors";
inline constexpr std::string_view kCompletionInterfaceLister = "$(_robstridectl_interfaces 2>/dev/null)";
inline constexpr std::string_view kCompletionHelpers = R"(_robstridectl_motors() {
  local i args=() dir=${XDG_CACHE_HOME:-$HOME/.cache}/robstridectl names cache
  for ((i = 1; i + 1 < COMP_CWORD; i++)); do
    case ${COMP_WORDS[i]} in
      --domain | --prefix | --keystore | --identity) args+=("${COMP_WORDS[i]}" "${COMP_WORDS[i + 1]}") ;;
    esac
  done
  cache=$dir/motors_$(printf '%s_' "${ROBSTRIDE_DOMAIN:-}" "${args[@]}" | tr -c 'A-Za-z0-9_.-' '_')
  if [[ -f $cache ]] && (($(date +%s) - $(stat -c %Y "$cache") < 10)); then
    cat "$cache"
  elif names=$(robstridectl "${args[@]}" --timeout 0.5 list 2>/dev/null | awk '/^  / { print $1; print $2 }') &&
    [[ -n $names ]]; then
    mkdir -p "$dir" && printf '%s\n' "$names" >"$cache"
    printf '%s\n' "$names"
  elif [[ -f $cache ]]; then
    cat "$cache"
  fi
}
# --direct's values: the CAN interfaces of this host and the serial adapters plugged in.
_robstridectl_interfaces() {
  local dev
  for dev in /sys/class/net/*; do
    [[ $(cat "$dev/type" 2>/dev/null) == 280 ]] && echo "${dev##*/}"
  done
  for dev in /dev/ttyUSB* /dev/ttyACM*; do
    [[ -e $dev ]] && echo "serial:$dev"
  done
}
)";

}  // namespace robstridectl
