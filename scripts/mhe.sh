#!/usr/bin/env bash
# The MHE report: builds the generator and the QEMU plugin, then runs
# bench/mhe_report.py, which builds examples/mhe_crane natively and for the
# Cortex-M4F and M7 boards and rewrites docs/MHE.md and docs/mhe/. Takes
# about two minutes; run it on an otherwise idle machine.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_report mhe_report.py irkgen insn_count -- "$@"
