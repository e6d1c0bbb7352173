# Shared by the firmware image's tests: the environment ctest gives them, a scratch directory
# and the QEMU run with the deterministic clock (-icount shift=1: 2 ns of guest time per instruction).
set -uo pipefail
: "${SLV_RUN_M7:?}" "${SLV_FIRMWARE_ELF:?}" "${SLV_GOLDEN_DIR:?}"
work=$(mktemp -d "${TMPDIR:-/tmp}/slv-firmware-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
run_image() {  # run_image <serial spec> <image args...>
  local serial=$1
  shift
  bash "$SLV_RUN_M7" -t 300 -s "$serial" -q -icount -q shift=1 "$@"
}
check() {  # check <condition text> <command...>: prints ok/FAIL, counts failures
  local what=$1
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
failures=0
