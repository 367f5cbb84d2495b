#!/usr/bin/env bash
# The NMPC report: builds the generator and the QEMU plugin, then runs
# bench/nmpc_report.py, which builds examples/nmpc_crane for erk4, gl2, gl4
# and gl6 natively and for the Cortex-M4F and M7 boards, and rewrites
# docs/NMPC.md and docs/nmpc/. Takes about ten minutes; run it on an
# otherwise idle machine.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_report nmpc_report.py irkgen insn_count -- "$@"
