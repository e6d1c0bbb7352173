#!/usr/bin/env bash
# The end-to-end stream: five golden frames of one configuration (straight_pipe_noisy's settings
# and sheet tables, read through the board's table storage) -> the frame loop -> the packet sink
# -> UART0 (-serial file). The capture must be tests/golden/protocol/stream_linear.bin bit for
# bit: the bytes the host build's shared code encodes from the same frames (slv_make_golden_packets;
# the host test "the golden stream decodes to the host extractor's result" decodes that file).
# A second run with telemetry every 2 frames adds two telemetry packets after frames 2 and 4.
source "$(dirname "$0")/common.sh"
frames=(straight_pipe_noisy yawed_pipe_rolled pipe_at_left_edge no_pipe_snow one_stripe)
paths=()
for f in "${frames[@]}"; do paths+=("$SLV_GOLDEN_DIR/$f.pgm"); done
golden=$SLV_GOLDEN_DIR/protocol/stream_linear.bin
stamp=(--stamp 1000000000000 11111 2000)  # protocol_golden.hpp's exposure_of()
n=${#frames[@]}

run_image "file:$work/uart.bin" "$SLV_FIRMWARE_ELF" stream --telemetry 0 "${stamp[@]}" \
  "$SLV_GOLDEN_DIR/straight_pipe_noisy.expected" "${paths[@]}" 2>"$work/stderr"
status=$?
cat "$work/stderr"
check "the image exits 0" test "$status" -eq 0
check "UART0 carries $golden bit for bit ($(stat -c %s "$golden") bytes)" cmp "$golden" "$work/uart.bin"
check "frames_emitted $n" grep -q "^telemetry frames_emitted $n$" "$work/stderr"
check "$((3 * n)) packets queued, no frame refused" grep -q "^packets queued $((3 * n)) frames_refused 0 packets_refused 0 " "$work/stderr"
check "nothing dropped" bash -c "! grep -E '^telemetry dropped [0-9]+ [1-9]' '$work/stderr'"

run_image "file:$work/uart_telemetry.bin" "$SLV_FIRMWARE_ELF" stream --telemetry 2 "${stamp[@]}" \
  "$SLV_GOLDEN_DIR/straight_pipe_noisy.expected" "${paths[@]}" 2>"$work/stderr2"
status=$?
first_two=$(($(sed -n 's/^straight_pipe_noisy.bin \([0-9]*\) .*/\1/p' "$SLV_GOLDEN_DIR/protocol/manifest.txt") +
             $(sed -n 's/^yawed_pipe_rolled.bin \([0-9]*\) .*/\1/p' "$SLV_GOLDEN_DIR/protocol/manifest.txt")))
check "with telemetry: the image exits 0" test "$status" -eq 0
check "with telemetry: two telemetry packets of 146 bytes more" \
  test "$(stat -c %s "$work/uart_telemetry.bin")" -eq $(($(stat -c %s "$golden") + 2 * 146))
check "with telemetry: the first two frames' $first_two bytes as before" cmp -n "$first_two" "$golden" "$work/uart_telemetry.bin"
check "with telemetry: a telemetry packet (sync, version 1, type 3) follows them" \
  test "$(od -An -tx1 -j "$first_two" -N 4 "$work/uart_telemetry.bin" | tr -d ' ')" = "a55a0103"
exit $((failures > 0))
