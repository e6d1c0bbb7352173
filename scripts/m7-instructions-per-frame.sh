#!/usr/bin/env bash
# Instructions per frame of the stripe extraction on the Cortex-M7 build, counted under QEMU with
# the insn TCG plugin: (count with 3 repetitions - count with 1) / 2, so loading the frame through
# semihosting is not counted. Prints one line per golden case and mode.
# usage: scripts/m7-instructions-per-frame.sh [mode...]
#   modes: extract floor rows histogram runs (whole frames); track acquire_rows acquire (line
#   streaming: a tracked frame, the first acquisition frame, both acquisition frames; a frame line
#   streaming cannot track or acquire prints "-")
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
elf=${SLV_M7_BUILD:-$root/build/m7}/tests/slv_extract_instructions_m7.elf
[ -f "$elf" ] || { echo "no $elf: build the m7 preset first" >&2; exit 2; }
modes=("$@")
[ ${#modes[@]} -gt 0 ] || modes=(extract floor)
# Empty where the run fails (a line-streaming mode on a frame it cannot track).
count() {
  local out
  if out=$(bash "$root/scripts/count-instructions.sh" "$elf" "$@" 2>/dev/null); then sed -n 's/^instructions: //p' <<<"$out"; fi
}
printf "%-48s %-10s %12s\n" case mode instructions/frame
for case in reference_pb_straight_pipe_parallel_noisy reference_a_flat_seabed_450_noisy reference_d_plate_700_noisy \
            straight_pipe_noisy yawed_pipe_rolled pipe_at_left_edge one_stripe saturated_converging_small no_pipe_snow \
            converging_seabed_open_noisy converging_cross_section_noisy converging_pipes_cross_noisy; do
  for mode in "${modes[@]}"; do
    one=$(count "$root/tests/golden/$case.expected" 1 "$mode" || true)
    three=$(count "$root/tests/golden/$case.expected" 3 "$mode" || true)
    if [ -z "$one" ] || [ -z "$three" ]; then
      printf "%-48s %-10s %12s\n" "$case" "$mode" "-"
    else
      printf "%-48s %-10s %12d\n" "$case" "$mode" $(( (three - one) / 2 ))
    fi
  done
done
