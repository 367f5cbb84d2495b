#!/usr/bin/env bash
# Worst-case stack of <prefix>integrate for the shipped models on the default
# board (Cortex-M4F, arm-none-eabi-gcc -O2), from GCC's per-function stack and
# call graph (-fstack-usage -fcallgraph-info=su, summed along the deepest
# path by qemu/firmware_info.py; libm's own stack is not included), against
# the documented bound 1 KiB + 48 NK sizeof(real) (docs/TARGETS.md).
#
#   bench/stack_study.sh [IRKGEN]   (default build/generator/irkgen)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
irkgen="${1:-$root/build/generator/irkgen}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf "%-18s %-9s %4s %10s %10s\n" configuration precision NK "stack B" "bound B"
for cfg in "crane gl4" "crane radau5" "crane erk4" "vanderpol gl2" "powerkite gl4" "pendulum gl4" "pendulum radau5" \
           "kite_dae gl4"; do
  read -r model method <<< "$cfg"
  for precision in single double; do
    name="${model}_${method}_${precision}"
    dir="$work/target/CMakeFiles/$name.dir"  # the layout firmware_info.worst_case_stack reads
    mkdir -p "$dir"
    "$irkgen" "$root/models/$model.irk" -o "$work" --method "$method" --steps 4 --precision "$precision" --prefix "${name}_"
    (cd "$dir" && arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -std=c89 -O2 \
      -fstack-usage -fcallgraph-info=su -c "$work/${name}_integrator.c" -o "$name.o")
    python3 - "$root/qemu" "$work" "$name" "$model $method" "$precision" <<'PY'
import os, sys
sys.path.insert(0, sys.argv[1])
import firmware_info
work, name = sys.argv[2], sys.argv[3]
header = os.path.join(work, name + "_integrator.h")
stack, _ = firmware_info.worst_case_stack(work, name, name + "_integrate")
nk = firmware_info.header_macro(header, name.upper() + "_NK")
print("%-18s %-9s %4d %10d %10d" % (sys.argv[4], sys.argv[5], nk, stack, firmware_info.stack_bound(header, name.upper() + "_")))
PY
  done
done
