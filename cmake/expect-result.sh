#!/usr/bin/env bash
# Runs a command that is meant to fail in a known way (a build check given a deliberate
# violation, a deliberate fault on the target) and passes only if it exits with the expected
# status AND its output matches every regex, so that a check broken in another way (tool
# missing, script error) does not pass as "failed as expected".
# usage: expect-result.sh -s <status|nonzero> [-m <extended-regex>]... -- <command> [args...]
# Exit 77 (skip) is passed through unless it is the expected status.
set -uo pipefail

usage() { echo "usage: $0 -s <status|nonzero> [-m <regex>]... -- <command> [args...]" >&2; exit 2; }
expected=""
regexes=()
while getopts "s:m:" opt; do
  case $opt in
    s) expected=$OPTARG ;;
    m) regexes+=("$OPTARG") ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
if [ -z "$expected" ] || [ $# -lt 1 ]; then usage; fi

output=$("$@" 2>&1)
status=$?
printf '%s\n' "$output"

if [ "$status" -eq 77 ] && [ "$expected" != 77 ]; then exit 77; fi
if [ "$expected" = nonzero ]; then
  [ "$status" -ne 0 ] || { echo "expect-result: expected a failure, got status 0" >&2; exit 1; }
elif [ "$status" -ne "$expected" ]; then
  echo "expect-result: expected status $expected, got $status" >&2
  exit 1
fi
for regex in "${regexes[@]}"; do
  if ! grep -Eq -- "$regex" <<<"$output"; then
    echo "expect-result: output does not match /$regex/" >&2
    exit 1
  fi
done
echo "expect-result: status $status and output as expected"
