#!/usr/bin/env bash
# The firmware in QEMU as a live source over tcp:// (docs/sdk.md, "Sources"): the end-to-end
# test's survey (slv-sim straight-pipe, 10 frames; slv_e2e_device_stream prepare), the image run
# with UART0 served on a TCP port (-serial tcp:127.0.0.1:PORT,server=on,wait=off), the SDK's
# source connecting to it, sending the commands and taking the packets (slv_qemu_tcp_source), and
# the bytes it read checked as firmware_e2e_survey_m7 checks its UART file: packets bit for bit
# the host build's, features the SDK's (slv_e2e_device_stream check).
# Needs SLV_RUN_M7, SLV_FIRMWARE_ELF and the host-release build's tools (SLV_HOST_BUILD_DIR);
# skipped (77) without them.
set -uo pipefail
: "${SLV_RUN_M7:?}" "${SLV_FIRMWARE_ELF:?}" "${SLV_HOST_BUILD_DIR:?}"
sim=$SLV_HOST_BUILD_DIR/host-tools/simulator/slv-sim
e2e=$SLV_HOST_BUILD_DIR/tests/slv_e2e_device_stream
client=$SLV_HOST_BUILD_DIR/tests/source/slv_qemu_tcp_source
for tool in "$sim" "$e2e" "$client"; do
  if [ ! -x "$tool" ]; then
    echo "skipped: $tool not built (cmake --build build/host-release --target slv-sim slv_e2e_device_stream slv_qemu_tcp_source)"
    exit 77
  fi
done
work=$(mktemp -d "${TMPDIR:-/tmp}/slv-qemu-source.XXXXXX")
trap 'rm -rf "$work"' EXIT
frames=10
start=$SECONDS
"$sim" -p straight-pipe --max-frames "$frames" -o "$work/survey" >/dev/null || { echo "FAIL slv-sim"; exit 1; }
"$e2e" prepare "$work/survey.slvrec" "$work" "$frames" >"$work/prepare.txt" || { echo "FAIL prepare"; exit 1; }
commands=$(sed -n 's/^commands \([0-9]*\)$/\1/p' "$work/prepare.txt")
paths=()
for ((k = 0; k < frames; k++)); do paths+=("$(printf '%s/frame_%03d.pgm' "$work" "$k")"); done
# A free port: bound by the kernel's choice, then released for QEMU (a race only with another
# program taking the same port in between).
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
bash "$SLV_RUN_M7" -t 300 -s "tcp:127.0.0.1:$port,server=on,wait=off" -q -icount -q shift=1 "$SLV_FIRMWARE_ELF" \
  stream --commands "$commands" --telemetry 0 --stamp 1000000000000 11111 2000 "$work/case.expected" "${paths[@]}" \
  2>"$work/stderr" &
qemu=$!
"$client" "$port" "$work/commands.bin" "$frames" "$work/uart.bin"
client_status=$?
wait $qemu
qemu_status=$?
failures=0
[ "$client_status" -eq 0 ] || { echo "FAIL the live source's checks (status $client_status)"; failures=$((failures + 1)); }
[ "$qemu_status" -eq 0 ] || { echo "FAIL the image exits $qemu_status"; cat "$work/stderr"; failures=$((failures + 1)); }
"$e2e" check "$work" "$work/uart.bin" || { echo "FAIL slv_e2e_device_stream check on the bytes the source read"; failures=$((failures + 1)); }
echo "wall time $((SECONDS - start)) s"
exit $((failures > 0))
