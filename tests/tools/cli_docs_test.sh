#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The man pages and the bash completion the programs print from their own command lines: every
# command is on the page, and the completion completes commands, subcommands and options.
set -euo pipefail
ctl=$1 daemon=$2 sim=$3 web=${4:-}  # robstride-web only where it is built
fail() { echo "FAILED: $*" >&2; exit 1; }

page=$("$ctl" man)
for section in '.TH ROBSTRIDECTL 1' '.SH COMMANDS' '.SS "param set"' '.SS "set\-mode"' '.SH EXIT STATUS' '.SH SEE ALSO'; do
  grep -qF -- "$section" <<<"$page" || fail "robstridectl man has no '$section'"
done
grep -qF '\fB\-\-verify\fR' <<<"$page" || fail "robstridectl man does not list param set --verify"
grep -q '^\.SS "man"' <<<"$page" && fail "the hidden man command is on the page"
"$daemon" --man-page | grep -qF '.TH ROBSTRIDED 8' || fail "robstrided --man-page"
"$daemon" --man-page | grep -qF '\fB\-\-config\fR' || fail "robstrided's page has no --config"
"$sim" --man-page | grep -qF '.TH ROBSTRIDE\-SIM 1' || fail "robstride-sim --man-page"

# Every page: EXAMPLES, and FILES with one tagged paragraph per path; only installed paths
# (no checkout-relative config/, docs/ or build/), read on a robot where there is no checkout.
pages=("robstridectl:$page" "robstrided:$("$daemon" --man-page)" "robstride-sim:$("$sim" --man-page)")
if [[ -n $web ]]; then pages+=("robstride-web:$("$web" --man-page)"); fi
for entry in "${pages[@]}"; do
  name=${entry%%:*} text=${entry#*:}
  grep -qx '.SH EXAMPLES' <<<"$text" || fail "$name's page has no EXAMPLES"
  grep -qx '.SH FILES' <<<"$text" || fail "$name's page has no FILES"
  files=$(sed -n '/^\.SH FILES$/,/^\.SH /p' <<<"$text")
  paths=$(grep -c '^\.I "/' <<<"$files" || true)
  tagged=$(grep -c '^\.TP$' <<<"$files" || true)
  ((paths > 0 && paths == tagged)) || fail "$name's FILES: $tagged entries, $paths of them an absolute path: $files"
  outside='(^|[^a-z/.])(config|docs|tools|lib|scripts|build)/|/work/|/tmp/'
  if grep -qE "$outside" <<<"$text"; then
    fail "$name's page names a path outside the installed tree: $(grep -E "$outside" <<<"$text")"
  fi
done

# shellcheck disable=SC1090
source <("$ctl" completion bash)
source "$(dirname "$0")/../lib/complete_words.sh"
[[ $(complete_words robstridectl par) == param ]] || fail "robstridectl par<TAB>: $(complete_words robstridectl par)"
[[ $(complete_words robstridectl param s) == set ]] || fail "robstridectl param s<TAB>: $(complete_words robstridectl param s)"
[[ $(complete_words robstridectl param set shoulder limit_spd 1 --ve) == --verify ]] ||
  fail "param set … --ve<TAB>: $(complete_words robstridectl param set shoulder limit_spd 1 --ve)"
[[ $(complete_words robstridectl --dom) == --domain ]] || fail "robstridectl --dom<TAB>"
[[ $(complete_words robstridectl ma) != *man* ]] || fail "the hidden man command completes"
# Values: modes, models, parameter names, and nothing but a file after -o.
[[ $(complete_words robstridectl set-mode shoulder p) == position ]] ||
  fail "set-mode shoulder p<TAB>: $(complete_words robstridectl set-mode shoulder p)"
[[ $(complete_words robstridectl move shoulder --mode d) == damp ]] || fail "move --mode d<TAB>"
[[ $(complete_words robstridectl --model el) == el-05 ]] || fail "--model el<TAB>: $(complete_words robstridectl --model el)"
[[ $(complete_words robstridectl decode --model cy) == cybergear ]] || fail "decode --model cy<TAB>"
[[ $(complete_words robstridectl param set shoulder limit_s) == limit_spd ]] ||
  fail "param set shoulder limit_s<TAB>: $(complete_words robstridectl param set shoulder limit_s)"
[[ $(complete_words robstridectl param set shoulder --type f32 loc_k) == loc_kp ]] ||
  fail "an option's value is no positional: $(complete_words robstridectl param set shoulder --type f32 loc_k)"
[[ $(complete_words robstridectl param dump shoulder -o s) != *status* ]] || fail "-o s<TAB> offers commands"
[[ $(complete_words robstridectl --direct s) != *status* ]] || fail "--direct s<TAB> offers commands"
echo "cli docs: man pages of ${#pages[@]} programs with EXAMPLES and FILES of installed paths, and bash completion of commands and options"
