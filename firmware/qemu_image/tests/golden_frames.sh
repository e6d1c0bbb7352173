#!/usr/bin/env bash
# The frame loop over golden frames (each case's settings, both sheet tables read through the
# board's table storage, its frame through the camera): the text the image writes on UART0 must
# be the "result" sections of the .expected files, byte for byte, in order; telemetry must count
# every frame seen, extracted and emitted, none dropped.
source "$(dirname "$0")/common.sh"
cases=(straight_pipe_noisy yawed_pipe_rolled pipe_at_left_edge no_pipe_snow one_stripe saturated_converging_small
       converging_cross_section_noisy)
args=()
: >"$work/expected.txt"
for c in "${cases[@]}"; do
  args+=("$SLV_GOLDEN_DIR/$c.expected")
  sed -n '/^result$/,$p' "$SLV_GOLDEN_DIR/$c.expected" >>"$work/expected.txt"
done
run_image "file:$work/uart.txt" "$SLV_FIRMWARE_ELF" run "${args[@]}" 2>"$work/stderr"
status=$?
cat "$work/stderr"
n=${#cases[@]}
check "the image exits 0" test "$status" -eq 0
check "UART0 carries the expected results of $n frames, byte for byte" cmp "$work/expected.txt" "$work/uart.txt"
check "frames_seen $n" grep -q "^telemetry frames_seen $n$" "$work/stderr"
check "frames_extracted $n" grep -q "^telemetry frames_extracted $n$" "$work/stderr"
check "frames_emitted $n" grep -q "^telemetry frames_emitted $n$" "$work/stderr"
check "nothing dropped" bash -c "! grep -E '^telemetry dropped [0-9]+ [1-9]' '$work/stderr'"
check "both tables loaded" test "$(grep -c '^telemetry table [01] loaded 1 storage ok check ' "$work/stderr")" -eq 2
exit $((failures > 0))
