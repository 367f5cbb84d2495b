#!/usr/bin/env bash
# ctest: installs the native build, builds this example out of tree against
# the installed package, and runs it on the netduinoplus2 machine under QEMU.
#   test.sh NATIVE_BUILD WORK
set -euo pipefail
build=$1 work=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$work/prefix/share/irkgen/toolchains/arm-none-eabi.cmake" \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
[[ -s $work/build/crane_firmware.elf.bin ]] || { echo "FAIL: no flashable .bin"; exit 1; }
out=$(timeout 60 qemu-system-arm -machine netduinoplus2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$work/build/crane_firmware.elf" 2>&1)
echo "$out"
grep -qx ok <<< "$out" || { echo "FAIL: the example did not finish"; exit 1; }
