#!/usr/bin/env bash
# Commands in on UART0 (a pipe chardev: QEMU 7.2's file chardev has no input): the `stream` mode
# takes three command packets before its frames (GetDeviceInfo; SetSetting image_width = 8, which
# must be refused naming the field; StartStreaming features only), then streams the five frames
# of stream.sh. UART0 out must carry the three replies (sequence numbers 0..2), then five feature
# packets alone (3..7) whose payloads are the feature payloads of stream_linear.bin.
source "$(dirname "$0")/common.sh"
packets=$(dirname "$0")/packets.pl
frames=(straight_pipe_noisy yawed_pipe_rolled pipe_at_left_edge no_pipe_snow one_stripe)
paths=()
for f in "${frames[@]}"; do paths+=("$SLV_GOLDEN_DIR/$f.pgm"); done
{
  perl "$packets" frame 40 0
  perl "$packets" frame 42 1 0108000000  # SetSetting: id 1 (image_width), value 8 (u32 LE)
  perl "$packets" frame 47 2 01          # StartStreaming: kStreamFeatures
} >"$work/commands.bin"
mkfifo "$work/uart.in" "$work/uart.out"
cat "$work/uart.out" >"$work/uart.bin" &
reader=$!
# Keep the FIFO open until the image ends (a closed pipe chardev would end its input).
{ cat "$work/commands.bin"; exec sleep 30; } >"$work/uart.in" &
writer=$!
run_image chardev:uart0 -q -chardev -q "pipe,id=uart0,path=$work/uart" "$SLV_FIRMWARE_ELF" stream --commands 3 --telemetry 0 \
  --stamp 1000000000000 11111 2000 "$SLV_GOLDEN_DIR/straight_pipe_noisy.expected" "${paths[@]}" 2>"$work/stderr"
status=$?
cat "$work/stderr"
kill $writer 2>/dev/null
wait $reader
perl "$packets" walk "$work/uart.bin" >"$work/out.txt"
walked=$?
perl "$packets" walk "$SLV_GOLDEN_DIR/protocol/stream_linear.bin" | awk '$1 == "01" { print $4 }' >"$work/golden_features.txt"
cut -c1-60 "$work/out.txt"
check "the image exits 0" test "$status" -eq 0
check "UART0 out is whole frames with good CRCs" test "$walked" -eq 0
check "types: 3 replies (0x60 0x62 0x67), then 5 feature packets" \
  test "$(awk '{ printf "%s ", $1 }' "$work/out.txt")" = "60 62 67 01 01 01 01 01 "
check "sequence numbers 0..7" test "$(awk '{ printf "%s ", $2 }' "$work/out.txt")" = "0 1 2 3 4 5 6 7 "
serial_hex=$(printf 'QEMU-MPS2-AN500' | od -An -tx1 | tr -d ' \n')
check "device info: status Ok, serial QEMU-MPS2-AN500" bash -c "awk 'NR == 1 { print \$4 }' '$work/out.txt' | grep -q '^4000..........$serial_hex'"
reason_hex=$(printf 'must be 16..1280 px' | od -An -tx1 | tr -d ' \n')
check "set image_width 8: Refused (3), field 1 (image_width), reason 'must be 16..1280 px'" \
  bash -c "awk 'NR == 2 { print \$4 }' '$work/out.txt' | grep -q '^4203....01..$reason_hex'"
check "start streaming: Ok, streams 1 (features)" bash -c "awk 'NR == 3 { print \$4 }' '$work/out.txt' | grep -q '^4700.*01$'"
check "the feature payloads are stream_linear.bin's" cmp <(awk 'NR > 3 { print $4 }' "$work/out.txt") "$work/golden_features.txt"
check "3 commands handled, none refused, no byte skipped" \
  grep -q "^commands handled 3 not_commands 0 replies_refused 0 reconfigure_failed 0 rx_bytes_skipped 0$" "$work/stderr"
exit $((failures > 0))
