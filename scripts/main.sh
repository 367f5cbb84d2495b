#!/usr/bin/env bash
# The main job: generate the crane integrator (models/crane.irk, default
# options: gl4, one step over 0.1 s, IFT-R sensitivities) in single precision,
# cross-compile it for the default board (mps2-an386, Cortex-M4F) and run it
# under QEMU: x(T), sensitivities, the error against the native double build,
# instruction and cycle counts, flash, RAM and stack.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_install_deps
build=${IRKGEN_BUILD:-$here/../build}
irkgen_build "$build" irkgen insn_count firmware_vectors firmware_mps2-an386 >/dev/null
python3 "$here/../qemu/main_job.py" --build "$build" --board mps2-an386
