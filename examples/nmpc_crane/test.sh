#!/usr/bin/env bash
# ctest: the crane NMPC example built out of tree against the installed
# package (cmake --install of the native build), as a user would build it.
#   test.sh native NATIVE_BUILD WORK
#       the QP solver's and the RTI's tests and the closed loop, natively in double and in
#       single precision; the double loop's trajectory is WORK/native.json
#   test.sh BOARD PRECISION NATIVE_BUILD WORK REFERENCE_JSON [DEADLINE_CYCLES]
#       the closed loop as firmware under qemu-system-arm, checked against
#       the native double trajectory, and every sample's real-time iteration
#       within DEADLINE_CYCLES estimated cycles when given
# Bounds: constraints kept to 1e-6 in double and 2e-5 in single (the QP's
# float feasibility tolerance, 1e-6 (1 + |bound|) with bounds up to 10); a
# double-precision board agrees with the native double loop to 1e-9
# relative, single precision to 1e-2 (both measured in docs/NMPC.md).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
check="python3 $here/closed_loop.py"

source "$here/../example_build.sh"

if [[ $1 == native ]]; then
  build=$2 work=$3
  example_install "$build" "$work"
  example_configure "$here" "$work" double -DNMPC_PRECISION=double
  example_configure "$here" "$work" single -DNMPC_PRECISION=single
  "$work/double/test_qp"
  "$work/single/test_qp"
  "$work/double/test_qp_limit"
  "$work/double/test_nmpc"
  "$work/single/test_nmpc"
  "$work/double/closed_loop" > "$work/double.txt"
  $check check "$work/double.txt" --tolerance 1e-6 --save "$work/native.json"
  "$work/single/closed_loop" > "$work/single.txt"
  $check check "$work/single.txt" --single --tolerance 2e-5 --against "$work/native.json" --bound 1e-2
  exit 0
fi

board=$1 precision=$2 build=$3 work=$4 reference=$5 deadline=${6:+--deadline $6}
example_install "$build" "$work"
example_configure "$here" "$work" firmware -DNMPC_BOARD="$board" -DNMPC_PRECISION="$precision" \
  -DCMAKE_TOOLCHAIN_FILE="$work/prefix/share/irkgen/toolchains/arm-none-eabi.cmake"
$check qemu "$work/firmware/closed_loop.elf" --board "$board" --boards-dir "$work/prefix/share/irkgen/boards" \
  --plugin "$build/tests/qemu/insn_count.so" --output "$work/firmware.txt" $deadline
if [[ $precision == single ]]; then
  $check check "$work/firmware.txt" --single --tolerance 2e-5 --against "$reference" --bound 1e-2
else
  $check check "$work/firmware.txt" --tolerance 1e-6 --against "$reference" --bound 1e-9
fi
