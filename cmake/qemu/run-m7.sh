#!/usr/bin/env bash
# Runs a semihosted Cortex-M7 ELF on QEMU's mps2-an500 and exits with the program's own status.
# Always under `timeout`: an unhandled fault or a hang on the target must not block a test run
# (exit 124 then, non-zero like any failure).
# usage: run-m7.sh [-t seconds] [-s serial] [-q qemu-arg]... <elf> [program args...]
# -s: what UART0 is connected to (QEMU's -serial: file:out.bin, chardev:<id>, ...); default none.
set -uo pipefail

timeout_s=${SLV_QEMU_TIMEOUT:-600}
qemu_extra=()
serial=none
while getopts "t:s:q:" opt; do
  case $opt in
    t) timeout_s=$OPTARG ;;
    s) serial=$OPTARG ;;
    q) qemu_extra+=("$OPTARG") ;;
    *) echo "usage: $0 [-t seconds] [-s serial] [-q qemu-arg]... <elf> [args...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "usage: $0 [-t seconds] [-q qemu-arg]... <elf> [args...]" >&2; exit 2; }
elf=$1
shift

# argv[0] is the ELF, then the program's arguments; a comma inside a QEMU option value is doubled.
sh_config="enable=on,target=native,arg=${elf//,/,,}"
for a in "$@"; do sh_config+=",arg=${a//,/,,}"; done

timeout -k 10 "$timeout_s" "${QEMU_SYSTEM_ARM:-qemu-system-arm}" -M mps2-an500 -nographic -monitor none \
  -serial "$serial" -semihosting-config "$sh_config" "${qemu_extra[@]}" -kernel "$elf" </dev/null
status=$?
if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
  echo "run-m7.sh: TIMEOUT after ${timeout_s} s: $elf" >&2
fi
exit "$status"
