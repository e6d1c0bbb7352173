#!/usr/bin/env bash
# Instructions per frame of the stripe extraction on the Cortex-M7 build, on the frames of a
# simulated survey (not the golden vectors): renders the first N frames of an slv-sim preset,
# prepares them as the end-to-end test does (PGM frames, the SDK's extraction settings and both
# compact tables: tests/tools/e2e_device_stream.cpp), and counts each frame as
# m7-instructions-per-frame.sh does ((3 extractions - 1) / 2). Prints "frame instructions" lines,
# then min / mean / max.
# usage: scripts/m7-survey-instructions.sh [frames (default 40)] [slv-sim preset (default straight-pipe)] [mode (default
#        extract; track: line streaming's tracked frame, windows from the same frame's whole-frame result)]
# Needs the host-release build (slv-sim, slv_e2e_device_stream), the m7 build and the insn plugin.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
frames=${1:-40}
preset=${2:-straight-pipe}
mode=${3:-extract}
host=${SLV_HOST_BUILD:-$root/build/host-release}
elf=${SLV_M7_BUILD:-$root/build/m7}/tests/slv_extract_instructions_m7.elf
for tool in "$host/host-tools/simulator/slv-sim" "$host/tests/slv_e2e_device_stream" "$elf"; do
  [ -x "$tool" ] || [ -f "$tool" ] || { echo "missing $tool: build host-release and m7 first" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$host/host-tools/simulator/slv-sim" -p "$preset" --max-frames "$frames" -o "$work/survey" >/dev/null 2>&1
"$host/tests/slv_e2e_device_stream" prepare "$work/survey.slvrec" "$work" "$frames" >/dev/null
# The case file names the tables the upload writes into the device's storage.
cp "$work/upload_laser1.table" "$work/device_laser1.table"
cp "$work/upload_laser2.table" "$work/device_laser2.table"
count() { bash "$root/scripts/count-instructions.sh" "$elf" "$@" | sed -n 's/^instructions: //p'; }
for ((k = 0; k < frames; k++)); do
  sed "s|^frame golden:.*|frame golden:$(printf 'frame_%03d.pgm' "$k")|" "$work/case.expected" >"$work/frame.expected"
  one=$(count "$work/frame.expected" 1 "$mode")
  three=$(count "$work/frame.expected" 3 "$mode")
  echo "$k $(( (three - one) / 2 ))"
done | tee "$work/counts.txt"
awk '{ s += $2; if (NR == 1 || $2 < lo) lo = $2; if ($2 > hi) hi = $2 } END { printf "min %d mean %d max %d over %d frames\n", lo, s / NR, hi, NR }' "$work/counts.txt"
