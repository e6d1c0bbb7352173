#!/bin/sh
# One bounded libFuzzer run (ctest of the fuzz preset, docs/robustness.md):
#   run-fuzzer.sh FUZZER SECONDS MAX_LEN WORK_DIR SEED_DIR...
# New inputs go to WORK_DIR (in the build tree); the seed folders in the source tree are only read.
# A crash, a sanitizer report, a leak or an input that takes over 10 s fails the run; the input is
# kept as WORK_DIR/crash-* (or timeout-*, leak-*, oom-*) to be added to the seeds once fixed.
set -eu
fuzzer=$1 seconds=$2 max_len=$3 work=$4
shift 4
mkdir -p "$work/corpus"
exec "$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$@"
