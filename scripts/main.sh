#!/usr/bin/env bash
# The main job: generate the crane integrator (models/crane.irk, default
# options: gl4, one step over 0.1 s, IFT-R sensitivities, double), build it
# natively, run it and compare with a CVODES reference.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_install_deps
build=${IRKGEN_BUILD:-$here/../build}
irkgen_build "$build" main_job >/dev/null
"$build/bench/main_job"
