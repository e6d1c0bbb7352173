#!/usr/bin/env bash
# Host -> UART0 RX: QEMU's file chardev has no input in QEMU 7.2, so UART0 is a pipe chardev
# (FIFOs <base>.in and <base>.out). 65536 bytes of every value go in; the firmware sends each
# byte it receives back; what comes out must be what went in, and the firmware must report no
# byte lost.
source "$(dirname "$0")/common.sh"
count=65536
perl -e 'srand(10); print map { chr(int(rand(256))) } 1 .. $ARGV[0]' $count >"$work/input.bin"
mkfifo "$work/uart.in" "$work/uart.out"
cat "$work/uart.out" >"$work/output.bin" &
reader=$!
cat "$work/input.bin" >"$work/uart.in" &
writer=$!
run_image chardev:uart0 -q -chardev -q "pipe,id=uart0,path=$work/uart" "$SLV_FIRMWARE_ELF" uart-echo $count 2>"$work/stderr"
status=$?
cat "$work/stderr"
# QEMU has closed the FIFO: the reader sees the end.
wait $reader
kill $writer 2>/dev/null
check "the image exits 0 (echoed $count bytes, none lost)" test "$status" -eq 0
check "the bytes that came back are the bytes sent" cmp "$work/input.bin" "$work/output.bin"
exit $((failures > 0))
