#!/usr/bin/env bash
# The single-versus-double study: builds the study firmware for every board
# (a separate build folder, configured with -DIRKGEN_STUDY=ON), runs it under
# QEMU and writes docs/PRECISION.md, docs/precision/precision.csv and
# docs/precision/work_precision.png.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_packages="$irkgen_packages python3-matplotlib"
irkgen_install_deps
build=${IRKGEN_STUDY_BUILD:-$here/../build-study}
if [[ ! -f $build/build.ninja ]]; then
  cmake -S "$here/.." -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DIRKGEN_STUDY=ON >/dev/null
fi
cmake --build "$build" --parallel "$(nproc)" --target irkgen insn_count firmware_vectors reference_crane \
  reference_vanderpol firmware_mps2-an386 firmware_mps2-an500 firmware_mps2-an385 firmware_netduinoplus2 \
  firmware_mps2-an505 firmware_mps3-an547 >/dev/null
# Debian's python3, where python3-matplotlib is installed (a python3 earlier
# on PATH may lack it; the study then writes no plot).
py=/usr/bin/python3
[[ -x $py ]] || py=python3
"$py" "$here/../qemu/study.py" --build "$build" --docs "$here/../docs"
