#!/usr/bin/env python3
"""The worst case of one call on every board: the table of docs/TARGETS.md
("Worst case per call") and the fit of the bound's cycle costs.

  python3 bench/worst_case.py --build build [--fit]

Runs, under QEMU, the worst-case firmware tests/qemu builds on every board:
each configuration as generated on its test vector ("typical": the path that
call takes) and with --worst-path (every step with all its recoveries, a
DAE's consistency with all its iterations), and prints per board and
precision the estimated cycles of both beside the header's
<PREFIX>WORST_CYCLES_<core> bound, with bound / worst. One run each: the
counts are deterministic.

--fit prints the least cycle costs per operation, math-function call and
step (CycleCost, generator/codegen/budget/budget.cpp) that bound the fitted
configurations' worst paths on each core and precision, times MARGIN: the
figures budget.cpp holds. The kite DAE and the quadrotor are not fitted:
they check the bound on models it was not fitted to.
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "qemu"))
import cycles  # noqa: E402
import run  # noqa: E402

MARGIN = 1.25
# (firmware name, model, irkgen options, fitted)
CONFIGS = [
    ("crane_gl4_n4", "crane", ["--method", "gl4", "--steps", "4"], True),
    ("crane_radau5_n4", "crane", ["--method", "radau5", "--steps", "4"], True),
    ("pendulum_radau5_n4", "pendulum", ["--method", "radau5", "--steps", "4"], True),
    ("chain4_gl4_n4", "chain", ["--method", "gl4", "--steps", "4", "--const", "N=4"], True),
    ("vanderpol_gl2_n4", "vanderpol", ["--method", "gl2", "--steps", "4"], True),
    ("kite_dae_gl4_n4", "kite_dae", ["--method", "gl4", "--steps", "4"], False),
    ("quadrotor_gl4_n4", "quadrotor", ["--method", "gl4", "--steps", "4"], False),
]
BOARDS = ["mps2-an385", "mps2-an386", "netduinoplus2", "mps2-an505", "mps2-an500", "mps3-an547"]
CORE_NAMES = {"cortex-m3": "Cortex-M3", "cortex-m4": "Cortex-M4F", "cortex-m33": "Cortex-M33",
              "cortex-m7": "Cortex-M7", "cortex-m55": "Cortex-M55"}


def worst_path_figures(irkgen, model, options, precision):
    """(operations, math-function calls, steps) of the worst path from --report."""
    out = subprocess.run([irkgen, os.path.join(ROOT, "models", model + ".irk"), "--report", "--precision", precision]
                         + options, check=True, capture_output=True, text=True).stdout
    m = re.search(r"worst path\s+(\d+) operations per call, (\d+) of them math-function calls", out)
    return int(m.group(1)), int(m.group(2)), int(options[options.index("--steps") + 1])


def measure(qemu_dir, board, name):
    """Estimated cycles of one firmware and its header's bound, or None if not built."""
    elf = os.path.join(qemu_dir, board, "target", name + ".elf")
    if not os.path.exists(elf):
        return None
    _, _, histogram, info = run.measure_built(qemu_dir, board, name)
    return cycles.estimate(histogram, info["core"]), run.worst_cycles_bound(elf, info["core"]), info["core"]


def fit(points):
    """The least (per_flop, per_math_call, per_step) with per_flop (F - M) +
    per_math_call M + per_step S >= cycles for every (cycles, F, M, S), over
    a grid of the last two, minimising the largest bound / cycles."""
    best = None
    for per_math in (0, 25, 50, 100, 200, 400, 800):
        for per_step in (0, 100, 300, 1000, 3000, 10000):
            per_flop = max(0.0, max((c - per_math * m - per_step * s) / (f - m) for c, f, m, s in points))
            worst = max((per_flop * (f - m) + per_math * m + per_step * s) / c for c, f, m, s in points)
            if best is None or worst < best[0]:
                best = (worst, per_flop, per_math, per_step)
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--fit", action="store_true")
    args = p.parse_args()
    irkgen = os.path.join(args.build, "generator", "irkgen")
    qemu_dir = os.path.join(args.build, "tests", "qemu")
    print("| board | precision | configuration | typical call | worst path | bound | bound / worst |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    points = {}
    for board in BOARDS:
        for precision in ("single", "double"):
            for name, model, options, fitted in CONFIGS:
                worst = measure(qemu_dir, board, "{}_worst_{}".format(name, precision))
                if worst is None:
                    continue
                typical = measure(qemu_dir, board, "{}_{}".format(name, precision))
                cycles_worst, bound, core = worst
                print("| {} ({}) | {} | {}{} | {} | {} | {} | {:.2f} |".format(
                    board, CORE_NAMES[core], precision, name.replace("_", " "), "" if fitted else " (not fitted)",
                    "{:,}".format(typical[0]) if typical else "", "{:,}".format(cycles_worst), "{:,}".format(bound),
                    bound / cycles_worst))
                if fitted:
                    points.setdefault((core, precision), []).append(
                        (cycles_worst,) + worst_path_figures(irkgen, model, options, precision))
    if args.fit:
        print("\nCycleCost {per_flop, per_math_call, per_step} x %.2f (largest bound / worst path before the margin):"
              % MARGIN)
        for (core, precision), pts in sorted(points.items()):
            worst, per_flop, per_math, per_step = fit(pts)
            print("  {} {}: {{{:.3g}, {:.3g}, {:.3g}}}  ({:.2f})".format(
                CORE_NAMES[core], precision, MARGIN * per_flop, MARGIN * per_math, MARGIN * per_step, worst))


if __name__ == "__main__":
    main()
