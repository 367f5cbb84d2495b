#!/usr/bin/env bash
# The benchmark report: builds the generator and the SUNDIALS programs, then
# runs bench/report.py, which rewrites docs/BENCHMARKS.md and docs/benchmarks/.
# Takes about half an hour; run it on an otherwise idle machine.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/deps.sh"
irkgen_report report.py irkgen insn_count bench_continuous_output sundials_sweep_vanderpol sundials_sweep_crane \
  sundials_sweep_powerkite sundials_sweep_pendulum sundials_sweep_kite_dae bench_arkode -- "$@"
