#!/usr/bin/env bash
# UART TX -> QEMU -serial file: the firmware sends 4000 records (an 8-digit record number and all
# 256 byte values shifted by it: 1,056,000 bytes); the host file must hold exactly those bytes.
source "$(dirname "$0")/common.sh"
records=4000
start=$(date +%s.%N)
run_image "file:$work/uart.bin" "$SLV_FIRMWARE_ELF" uart-pattern $records 2>"$work/stderr"
status=$?
end=$(date +%s.%N)
cat "$work/stderr"
perl -e 'for my $k (0 .. $ARGV[0] - 1) { print sprintf("%08d", $k), map { chr(($_ + $k) % 256) } 0 .. 255 }' $records >"$work/expected.bin"
bytes=$(stat -c %s "$work/uart.bin" 2>/dev/null || echo 0)
echo "wall time $(echo "$end - $start" | bc) s for $bytes bytes (QEMU start-up included)"
check "the image exits 0" test "$status" -eq 0
check "the file holds $(stat -c %s "$work/expected.bin") bytes, byte for byte the pattern" cmp "$work/expected.bin" "$work/uart.bin"
exit $((failures > 0))
