# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Sourced after robstridectl's completion script: complete_words WORD… prints what completing the
# last word offers, as bash would on TAB.
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _robstridectl_complete
  echo "${COMPREPLY[*]}"
}
