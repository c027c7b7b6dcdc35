#!/bin/bash
# The shell's completion of bridgemc and its man page, as a user meets them (ctest, label cli):
# completion_check.sh BRIDGEMC COMPLETION_SCRIPT MAN_PAGE
# Each check names what it expected; the first failure exits 1.
set -u
program=$1 script=$2 man=$3
# shellcheck source=/dev/null
source "$script"
fail() { echo "FAILED: $*"; exit 1; }
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _bridgemc
  echo " ${COMPREPLY[*]} "
}
expect() {  # expect "WORDS..." -- the completion of the words must hold every expected word
  local got words=$1
  got=$(complete_words "$program" $words)
  shift
  for w in "$@"; do
    [[ "$got" == *" $w "* ]] || fail "completing 'bridgemc $words' gave '$got', not $w"
  done
}
expect "con" converge
expect "st" study
expect "s" simulate study
expect "study re" resume report replay
expect "converge --ro" --roads --road-class
expect "converge --p9" --p95-width
expect "study run --th" --threads
expect "study replay --sa" --sample
expect "simulate --pa" --patch --path
# A command's every option: each --help option of simulate completes from its first letters.
for option in $("$program" simulate --help | grep -o -- '--[a-z0-9][a-z0-9-]*' | sort -u); do
  expect "simulate ${option:0:4}" "$option"
done
complete -p bridgemc >/dev/null 2>&1 || fail "the script registers no completion for bridgemc"

# The man page: made by help2man from this build's help; every command's section and options.
[ -s "$man" ] || fail "no man page at $man"
for section in "bridgemc modes" "bridgemc simulate" "bridgemc converge" "bridgemc study run" \
               "bridgemc study replay" "EXIT STATUS"; do
  grep -q "$section" "$man" || fail "the man page has no '$section'"
done
grep -q -- "--p95-width" "$man" || fail "the man page lacks converge's --p95-width"
version=$("$program" --version | head -1 | awk '{print $2}')
grep -q "$version" "$man" || fail "the man page is not of version $version"
if command -v man >/dev/null; then
  man -l "$man" 2>/dev/null | grep -q "COMMANDS" || fail "man -l does not render the page"
fi
echo "completion and man page: ok"
