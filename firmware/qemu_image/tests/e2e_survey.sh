#!/usr/bin/env bash
# End to end (docs/firmware.md "End to end"): a short survey rendered now by slv-sim (straight-pipe
# preset, 10 frames) -> PGM files, the SDK's settings and compact tables (slv_e2e_device_stream
# prepare) -> the firmware in QEMU. Its table storage is empty at boot: the host uploads both
# compact tables over UART0 in 512-byte chunks with their CRC, sets what the case file cannot
# carry, does three time syncs and starts streaming features and profiles; the frames' packets
# come back on UART0 -> the SDK's StreamDecoder (slv_e2e_device_stream check): packets bit for bit
# the host build's, features the SDK's, eq. 5 within 0.05 mm / 0.01 deg of the double eq. 5.
# A second run without the upload: its frame is not extracted and goes out as a feature packet
# saying NotConfigured, the 3D fields absent.
# Needs the host-release build's slv-sim and slv_e2e_device_stream (SLV_HOST_BUILD_DIR); skipped
# (77) without them.
source "$(dirname "$0")/common.sh"
: "${SLV_HOST_BUILD_DIR:?}"
sim=$SLV_HOST_BUILD_DIR/host-tools/simulator/slv-sim
host=$SLV_HOST_BUILD_DIR/tests/slv_e2e_device_stream
for tool in "$sim" "$host"; do
  if [ ! -x "$tool" ]; then
    echo "skipped: $tool not built (cmake --build --preset host-release --target slv-sim slv_e2e_device_stream)"
    exit 77
  fi
done
frames=10
start=$SECONDS
"$sim" -p straight-pipe --max-frames "$frames" -o "$work/survey" >/dev/null || { echo "FAIL slv-sim"; exit 1; }
"$host" prepare "$work/survey.slvrec" "$work" "$frames" | tee "$work/prepare.txt" || { echo "FAIL prepare"; exit 1; }
commands=$(sed -n 's/^commands \([0-9]*\)$/\1/p' "$work/prepare.txt")
paths=()
for ((k = 0; k < frames; k++)); do paths+=("$(printf '%s/frame_%03d.pgm' "$work" "$k")"); done
stamp=(--stamp 1000000000000 11111 2000)  # e2e_device_stream.cpp's exposures

# run_uart <commands file> <out file> <stderr file> <image args...>: UART0 through a pipe chardev.
run_uart() {
  local in=$1 out=$2 err=$3
  shift 3
  rm -f "$work/uart.in" "$work/uart.out"
  mkfifo "$work/uart.in" "$work/uart.out"
  cat "$work/uart.out" >"$out" &
  local reader=$!
  # Keep the FIFO open until the image ends (a closed pipe chardev would end its input).
  { cat "$in"; exec sleep 120; } >"$work/uart.in" &
  local writer=$!
  run_image chardev:uart0 -q -chardev -q "pipe,id=uart0,path=$work/uart" "$SLV_FIRMWARE_ELF" "$@" 2>"$err"
  local status=$?
  kill $writer 2>/dev/null
  wait $reader
  return $status
}

run_uart "$work/commands.bin" "$work/uart.bin" "$work/stderr" stream --commands "$commands" --telemetry 0 "${stamp[@]}" \
  "$work/case.expected" "${paths[@]}"
status=$?
cat "$work/stderr"
check "the image exits 0" test "$status" -eq 0
check "$commands commands handled, no byte skipped, one reconfiguration failed (laser 1's table alone)" \
  grep -q "^commands handled $commands not_commands 0 replies_refused 0 reconfigure_failed 1 rx_bytes_skipped 0$" "$work/stderr"
check "both tables loaded from the storage the upload wrote" \
  bash -c "grep -q '^telemetry table 0 loaded 1 ' '$work/stderr' && grep -q '^telemetry table 1 loaded 1 ' '$work/stderr'"
check "the stored tables are the uploaded ones" \
  bash -c "cmp '$work/device_laser1.table' '$work/upload_laser1.table' && cmp '$work/device_laser2.table' '$work/upload_laser2.table'"
check "$frames frames emitted, none dropped" \
  bash -c "grep -q '^telemetry frames_emitted $frames$' '$work/stderr' && ! grep -E '^telemetry dropped [0-9]+ [1-9]' '$work/stderr'"
"$host" check "$work" "$work/uart.bin"
check "the SDK's decoder: every check of slv_e2e_device_stream" test $? -eq 0

# Without the upload: no tables, the frame is not extracted (NotConfigured) but still emitted.
rm -f "$work/device_laser1.table" "$work/device_laser2.table"
run_uart "$work/commands_no_upload.bin" "$work/uart_no_upload.bin" "$work/stderr_no_upload" stream --commands 1 --telemetry 0 \
  "${stamp[@]}" "$work/case.expected" "${paths[0]}"
status=$?
check "without the upload: the image exits 0" test "$status" -eq 0
check "without the upload: it says it awaits the tables" grep -q "awaiting the upload" "$work/stderr_no_upload"
check "without the upload: the frame emitted, not extracted" \
  bash -c "grep -q '^telemetry frames_emitted 1$' '$work/stderr_no_upload' && grep -q '^telemetry frames_extracted 0$' '$work/stderr_no_upload'"
"$host" check "$work" "$work/uart_no_upload.bin" --no-upload
check "without the upload: the decoder sees StartStreaming's reply and one NotConfigured feature packet" test $? -eq 0
# Line streaming: the same upload and frames through slv_firmware_qemu_line; its packets must equal
# the host build of line streaming's extraction bit for bit, and its tracked frames of the moving
# survey have the whole frame's status (e2e_device_stream check --line).
if [ -n "${SLV_FIRMWARE_LINE_ELF:-}" ]; then
  rm -f "$work/device_laser1.table" "$work/device_laser2.table"
  SLV_FIRMWARE_ELF=$SLV_FIRMWARE_LINE_ELF run_uart "$work/commands.bin" "$work/uart_line.bin" "$work/stderr_line" stream \
    --commands "$commands" --telemetry 0 "${stamp[@]}" "$work/case.expected" "${paths[@]}"
  status=$?
  cat "$work/stderr_line"
  check "line streaming: the image exits 0" test "$status" -eq 0
  check "line streaming: $frames frames emitted, none dropped" \
    bash -c "grep -q '^telemetry frames_emitted $frames$' '$work/stderr_line' && ! grep -E '^telemetry dropped [0-9]+ [1-9]' '$work/stderr_line'"
  "$host" check "$work" "$work/uart_line.bin" --line
  check "line streaming: the packets are the host build's, the tracked frames the whole frame's status" test $? -eq 0
fi
echo "wall time $((SECONDS - start)) s"
exit $((failures > 0))
