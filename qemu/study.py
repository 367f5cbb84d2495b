#!/usr/bin/env python3
"""The single-versus-double study: runs every study firmware (IRKGEN_STUDY
build) on every board under QEMU and writes docs/PRECISION.md, a CSV and a
work-precision plot: per model, method, step count, board and precision, the
error against a tight CVODES reference, instructions and estimated cycles,
flash, RAM and worst-case stack."""
import argparse
import csv
import glob
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycles  # noqa: E402
import firmware_info  # noqa: E402
import run  # noqa: E402

BOARDS = ["mps2-an386", "mps2-an500", "mps2-an385", "netduinoplus2", "mps2-an505", "mps3-an547"]
NAME = re.compile(r"study_(?P<model>[a-z]+)_(?P<method>[a-z0-9]+)_n(?P<steps>\d+)_(?P<precision>single|double)$")


def reference(build, model, vector):
    """CVODES x(T) for the inputs of a test vector (bench/reference_cli.cpp)."""
    nu, np_ = vector["sizes"]
    args = vector["test_t0_array"] + vector["test_x0"] + vector["test_u"][:nu] + vector["test_p"][:np_]
    exe = os.path.join(build, "bench", "reference_" + model)
    out = subprocess.run([exe] + ["{:.17g}".format(v) for v in args], check=True, capture_output=True,
                         text=True).stdout
    return [float(v) for v in out.split()[1:]]


def measure(build, board, elf):
    qemu_dir = os.path.join(build, "tests", "qemu")
    cross = os.path.join(qemu_dir, board)
    name = os.path.basename(elf)[:-4]
    output, instructions, histogram, info = run.measure_built(qemu_dir, board, name)
    m = NAME.match(name)
    result = run.parse(output, double=m.group("precision") == "double")
    text, data, bss = firmware_info.integrator_sizes(cross, name)
    stack, _ = firmware_info.worst_case_stack(cross, name, name + "_integrate")
    return {
        "model": m.group("model"), "method": m.group("method"), "steps": int(m.group("steps")),
        "precision": m.group("precision"), "board": board, "core": info["core"], "fpu": info["fpu"],
        "x": result["x"], "instructions": instructions, "cycles": cycles.estimate(histogram, info["core"]),
        "flash": text, "ram": data + bss + firmware_info.symbol_size(elf, "memory"), "stack": stack,
        "stack_measured": result["stack_bytes"], "vector": os.path.join(qemu_dir, "vectors", name + "_vectors.h"),
    }


def tool_version(cmd):
    return subprocess.run(cmd, capture_output=True, text=True).stdout.splitlines()[0]


def write_markdown(path, rows, floors, plot):
    lines = ["# Single versus double precision on Cortex-M", "",
             "Written by `scripts/study.sh` (qemu/study.py); do not edit. Every figure comes from the generated",
             "code run under `qemu-system-arm`: {}; compiled by {} at -O2.".format(
                 tool_version(["qemu-system-arm", "--version"]), tool_version(["arm-none-eabi-gcc", "--version"])),
             "",
             "- **error**: max over states of |x_i - x_ref,i| / |x_ref,i| at t = 0.1 s, x_ref from CVODES (BDF,",
             "  rtol = atol = 1e-13), the crane and Van der Pol scenarios of tests/qemu (sensitivities on).",
             "- **instructions**: exact, one integrate call, counted by the project's TCG plugin",
             "  (qemu/plugin/insn_count.c).",
             "- **cycles**: an *estimate* from the instruction histogram and each core's timings in",
             "  qemu/cycles.py (the Cortex-M4/M7 TRMs; the M33 as the M4; the M55 after LLVM's scheduling",
             "  model); no pipeline, wait-state or dual-issue model.",
             "- **flash**: the integrator object's text; **RAM**: its data + bss plus the caller-owned memory",
             "  struct; **stack**: worst case over the integrator's call graph from `-fcallgraph-info=su`",
             "  (libm's sinf/cosf excluded), and the measured high-water mark of the whole test firmware.",
             "- Boards: mps2-an386 (Cortex-M4F, single FPU), mps2-an500 (Cortex-M7, double FPU),",
             "  mps2-an385 (Cortex-M3, soft float), netduinoplus2 (STM32F405, Cortex-M4F), mps2-an505",
             "  (Cortex-M33, single FPU), mps3-an547 (Cortex-M55, double FPU and MVE). Double precision",
             "  is not built for single-FPU boards (it would be soft float).", ""]
    lines += ["## Error floor of single precision", "",
              "**rounding** is the distance of a single-precision run from the double-precision run of the same",
              "integrator (Cortex-M7), max over states of the relative difference; the floor is its largest value",
              "over the step counts and boards. Once the discretisation error (the double column) is below the",
              "floor, more steps buy nothing in float. The distance is not only rounding: the Newton iterations",
              "stop at each precision's own tolerance (`--newton-tol` 1e-3 in single, 1e-5 in double) and, at",
              "coarse steps, may refactorise a different number of times (docs/ROBUSTNESS.md), so the largest",
              "distances are at the fewest steps, where the discretisation error is far larger still.", "",
              "| model | method | single-precision floor | smallest double-precision error studied |",
              "| --- | --- | --- | --- |"]
    for (model, method), (floor, best) in sorted(floors.items()):
        lines.append("| {} | {} | {:.2e} | {:.2e} |".format(model, method, floor, best))
    lines += ["", "## All runs", ""]
    if plot:
        lines += ["![work-precision](precision/work_precision.png)", ""]
    lines += ["| model | method | steps | board | precision | error | rounding | instructions | est. cycles | flash | "
              "RAM | stack (worst / measured) |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        rounding = "" if r["rounding"] != r["rounding"] else "{:.1e}".format(r["rounding"])
        lines.append("| {model} | {method} | {steps} | {board} | {precision} | {error:.2e} | {r} | {instructions} | "
                     "{cycles} | {flash} | {ram} | {stack} / {stack_measured} |".format(r=rounding, **r))
    lines += ["", "The same data: [precision/precision.csv](precision/precision.csv).", ""]
    open(path, "w").write("\n".join(lines))


def plot(path, rows):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, model in zip(axes, ["crane", "vanderpol"]):
        for board, precision, style in [("mps2-an386", "single", "o-"), ("mps2-an500", "double", "s--"),
                                        ("mps2-an500", "single", "^:")]:
            for method in sorted({r["method"] for r in rows if r["model"] == model}):
                pts = sorted((r["cycles"], r["error"]) for r in rows if r["model"] == model and r["board"] == board
                             and r["precision"] == precision and r["method"] == method)
                if pts:
                    ax.loglog([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], style,
                              label="{} {} {}".format(method, precision, board))
        ax.set_title(model)
        ax.set_xlabel("estimated cycles per call")
        ax.set_ylabel("max relative error at t = 0.1 s")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return True


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True, help="native build folder configured with -DIRKGEN_STUDY=ON")
    p.add_argument("--docs", required=True)
    a = p.parse_args()
    rows, refs = [], {}
    for board in BOARDS:
        for elf in sorted(glob.glob(os.path.join(a.build, "tests", "qemu", board, "target", "study_*.elf"))):
            r = measure(a.build, board, elf)
            if r["model"] not in refs:
                refs[r["model"]] = reference(a.build, r["model"], firmware_info.vector(r["vector"]))
            ref = refs[r["model"]]
            r["error"] = max(abs(v - w) / abs(w) for v, w in zip(r["x"], ref))
            rows.append(r)
            print("{board:<14} {model:<10} {method:<7} n={steps:<3} {precision:<6} error {error:.2e} "
                  "instructions {instructions}".format(**r), flush=True)
    rows.sort(key=lambda r: (r["model"], r["method"], r["steps"], BOARDS.index(r["board"]), r["precision"]))
    # Rounding error of single precision: the distance of each single run from
    # the double run of the same integrator on the Cortex-M7; its largest value
    # over the step counts is the floor below which float cannot go.
    doubles = {(r["model"], r["method"], r["steps"]): r for r in rows
               if r["precision"] == "double" and r["board"] == "mps2-an500"}
    floors = {}
    for r in rows:
        d = doubles.get((r["model"], r["method"], r["steps"]))
        r["rounding"] = (max(abs(v - w) / abs(w) for v, w in zip(r["x"], d["x"]))
                         if r["precision"] == "single" and d else float("nan"))
        if r["precision"] == "single" and d:
            key = (r["model"], r["method"])
            floor, best = floors.get(key, (0.0, 1.0))
            floors[key] = (max(floor, r["rounding"]), min(best, d["error"]))
    out_dir = os.path.join(a.docs, "precision")
    os.makedirs(out_dir, exist_ok=True)
    fields = ["model", "method", "steps", "board", "core", "precision", "error", "rounding", "instructions", "cycles",
              "flash", "ram", "stack", "stack_measured"]
    with open(os.path.join(out_dir, "precision.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    has_plot = plot(os.path.join(out_dir, "work_precision.png"), rows)
    write_markdown(os.path.join(a.docs, "PRECISION.md"), rows, floors, has_plot)
    print("wrote {}".format(os.path.join(a.docs, "PRECISION.md")))


if __name__ == "__main__":
    main()
