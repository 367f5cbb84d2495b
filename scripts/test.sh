#!/usr/bin/env bash
# Every test: builds the generator, generates the test integrators, builds
# them and runs the whole ctest suite (unit, accuracy, contract).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_install_deps
build=${IRKGEN_BUILD:-$here/../build}
irkgen_build "$build"
cd "$build"
ctest --output-on-failure --parallel "$(nproc)" "$@"
