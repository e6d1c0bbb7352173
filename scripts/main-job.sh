#!/usr/bin/env bash
# The product's main job on a fresh Debian 12 machine: installs the packages, builds the host tools
# and runs them. Today that is the sensor's stripe extraction (the code the firmware runs) on the
# reference frames beside the checkout; later issues replace it with a simulated pipeline survey.
# usage: scripts/main-job.sh [slv-extract arguments...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j 2 --target slv-extract
./build/host-release/host-tools/extract/slv-extract "$@"
