#!/usr/bin/env bash
# Everything CI checks: install the packages, configure and build the four presets
# (host-release, host-asan, m7, fuzz), build QEMU's instruction-count plugin, run every ctest
# (fuzz: a bounded libFuzzer run of each reader, docs/robustness.md).
# Goes on after a failure so that one run shows them all; exits non-zero if anything failed.
set -uo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.." || exit 1
presets=(host-release host-asan m7 fuzz)
failed=()

step() {
  local name=$1
  shift
  echo "=== $name"
  local start=$SECONDS
  if "$@"; then
    echo "=== $name: ok ($((SECONDS - start)) s)"
  else
    echo "=== $name: FAILED ($((SECONDS - start)) s)"
    failed+=("$name")
    return 1
  fi
}

step setup bash scripts/setup.sh || exit 1

built=()
for preset in "${presets[@]}"; do
  step "configure $preset" cmake --preset "$preset" &&
    step "build $preset" cmake --build --preset "$preset" -j 2 &&
    built+=("$preset")
done

step "qemu insn plugin" bash scripts/build-qemu-insn-plugin.sh

for preset in "${built[@]}"; do
  step "test $preset" ctest --preset "$preset" --output-on-failure
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "test-all: FAILED: ${failed[*]}"
  exit 1
fi
echo "test-all: all presets configured, built and tested"
