#!/usr/bin/env bash
# ctest: the crane MHE example built out of tree against the installed
# package (cmake --install of the native build), as a user would build it.
#   test.sh native NATIVE_BUILD WORK
#       the estimator's tests (double), the three estimators and the closed
#       loop natively in double and in single precision: no iteration fails, continuous output estimates as
#       well as the brute force (every state group's error within 10% of its),
#       the closed loop keeps the control bounds, single agrees with double;
#       the double outputs are WORK/double/*.txt
#   test.sh BOARD PRECISION NATIVE_BUILD WORK REFERENCE_DIR
#       the three estimators and the closed loop as firmware under
#       qemu-system-arm, the estimates checked against the native double ones
# Bounds: single against double 1e-2 relative to each state's range (the
# estimator's float Riccati recursion, measured in docs/MHE.md), a
# double-precision board 1e-9; control bounds 1e-6 in double, 2e-5 in single.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
check="python3 $here/estimates.py"

source "$here/../example_build.sh"

if [[ $1 == native ]]; then
  build=$2 work=$3
  example_install "$build" "$work"
  example_configure "$here" "$work" double -DMHE_PRECISION=double
  example_configure "$here" "$work" single -DMHE_PRECISION=single
  "$work/double/test_mhe"
  for precision in double single; do
    flag=$([[ $precision == single ]] && echo --single || true)
    for estimator in continuous averaged brute_force closed_loop; do
      program=$([[ $estimator == closed_loop ]] && echo closed_loop || echo "estimate_$estimator")
      "$work/$precision/$program" > "$work/$precision/$estimator.txt"
    done
    $check rmse "$work/$precision/continuous.txt" $flag --as-good-as "$work/$precision/brute_force.txt" --within 0.1
    $check rmse "$work/$precision/averaged.txt" $flag
    $check rmse "$work/$precision/brute_force.txt" $flag
  done
  $check loop "$work/double/closed_loop.txt" --tolerance 1e-6
  $check loop "$work/single/closed_loop.txt" --single --tolerance 2e-5
  for estimator in continuous averaged brute_force; do
    $check rmse "$work/single/$estimator.txt" --single --against "$work/double/$estimator.txt" --bound 1e-2
  done
  exit 0
fi

board=$1 precision=$2 build=$3 work=$4 reference=$5
example_install "$build" "$work"
example_configure "$here" "$work" firmware -DMHE_BOARD="$board" -DMHE_PRECISION="$precision" \
  -DCMAKE_TOOLCHAIN_FILE="$work/prefix/share/irkgen/toolchains/arm-none-eabi.cmake"
flag=$([[ $precision == single ]] && echo --single || true)
bound=$([[ $precision == single ]] && echo 1e-2 || echo 1e-9)
tolerance=$([[ $precision == single ]] && echo 2e-5 || echo 1e-6)
for estimator in continuous averaged brute_force closed_loop; do
  program=$([[ $estimator == closed_loop ]] && echo closed_loop || echo "estimate_$estimator")
  $check qemu "$work/firmware/$program.elf" --board "$board" --boards-dir "$work/prefix/share/irkgen/boards" \
    --plugin "$build/tests/qemu/insn_count.so" --output "$work/$estimator.txt" $flag
  [[ $estimator == closed_loop ]] || $check rmse "$work/$estimator.txt" $flag --against "$reference/$estimator.txt" --bound "$bound"
done
$check loop "$work/closed_loop.txt" $flag --tolerance "$tolerance"
