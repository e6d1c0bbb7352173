#!/usr/bin/env bash
# Installs every Debian package the project needs to build and test (host, Cortex-M7, QEMU).
# Idempotent: installs only what is missing, and runs `apt-get update` once, only then.
# Runs as root, or through sudo when that is available.
set -euo pipefail

packages=(
  # host build and tests
  cmake ninja-build pkg-config g++
  catch2 libbenchmark-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libeigen3-dev
  libopencv-dev
  # the SDK's USB transport (libusb bulk stream, hidapi control; docs/usb.md) and its emulated-device
  # test (umockdev with GLib)
  libusb-1.0-0-dev libhidapi-dev umockdev libumockdev-dev
  # the readers' fuzz targets (the fuzz preset): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # Cortex-M7 cross build (newlib with C++) and the emulated board
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm
  # the firmware's QEMU tests frame packets in Perl (Compress::Zlib's crc32)
  perl
  # QEMU's instruction-count plugin: source unpacking (dpkg-source, xz) and its GLib build
  dpkg-dev xz-utils libglib2.0-dev
)
# Installed without their recommends (PCL's pull in desktop viewers): point-cloud evaluation.
lean_packages=(libpcl-dev)

is_missing() { [ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" != installed ]; }
missing=()
for p in "${packages[@]}"; do is_missing "$p" && missing+=("$p"); done
lean_missing=()
for p in "${lean_packages[@]}"; do is_missing "$p" && lean_missing+=("$p"); done
if [ ${#missing[@]} -eq 0 ] && [ ${#lean_missing[@]} -eq 0 ]; then
  echo "setup: all $(( ${#packages[@]} + ${#lean_packages[@]} )) packages are installed"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  as_root=(sudo)
fi

echo "setup: installing ${missing[*]} ${lean_missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
if [ ${#missing[@]} -gt 0 ]; then
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
fi
if [ ${#lean_missing[@]} -gt 0 ]; then
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${lean_missing[@]}"
fi
