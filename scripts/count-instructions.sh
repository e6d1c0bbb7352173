#!/usr/bin/env bash
# Runs a semihosted Cortex-M7 ELF on QEMU (cmake/qemu/run-m7.sh) with the insn TCG plugin and
# prints the number of guest instructions it executed, a repeatable proxy for cycles.
# Exits with the program's own status; 77 if the plugin is not built
# (scripts/build-qemu-insn-plugin.sh), 3 if QEMU reported no count.
# usage: count-instructions.sh <elf> [program args...]
# The last line printed is "instructions: <N>".
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
plugin=${SLV_INSN_PLUGIN:-$root/build/qemu-plugins/libinsn.so}
[ $# -ge 1 ] || { echo "usage: $0 <elf> [args...]" >&2; exit 2; }
if [ ! -f "$plugin" ]; then
  echo "count-instructions: no plugin at $plugin; run scripts/build-qemu-insn-plugin.sh" >&2
  exit 77
fi

log=$(mktemp)
trap 'rm -f "$log"' EXIT
# inline=on: one counter bumped by inline TCG ops, far faster than a callback per instruction.
bash "$root/cmake/qemu/run-m7.sh" -q -plugin -q "$plugin,inline=on" -q -d -q plugin -q -D -q "$log" "$@"
status=$?

count=$(sed -n 's/^insns: \([0-9][0-9]*\)$/\1/p' "$log" | tail -n 1)
if [ -z "$count" ]; then
  echo "count-instructions: QEMU reported no instruction count (status $status):" >&2
  cat "$log" >&2
  [ "$status" -ne 0 ] && exit "$status"
  exit 3
fi
echo "instructions: $count"
exit "$status"
