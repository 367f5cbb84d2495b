#!/usr/bin/env python3
"""Reproduces the thesis's Table 6.10 (section 6.8: real-time iteration NMPC of
the crane) with examples/nmpc_crane and writes docs/NMPC.md, with the closed
loop's figures in docs/nmpc/.

1. Step sizes: for erk4, gl2, gl4 and gl6 the fewest integrator steps per
   0.1 s sample whose error over the 1 s horizon (ten chained calls from the
   thesis's crane state, the largest state error relative to max(1, |x|),
   against radau5 with 1000 steps per sample) is at most 1e-3, the thesis's
   "about 1e-3".
2. For each method at that step size, the example is built out of tree
   against the installed package (as tests/ do), natively in double precision
   and as firmware for mps2-an386 (Cortex-M4F, single) and mps2-an500
   (Cortex-M7, double); gl4 alone for mps2-an505 (Cortex-M33, single) and
   mps3-an547 (Cortex-M55, single, with and without MVE). Native: wall-clock time of every phase of the
   real-time iteration, each sample's fastest of the closed loop's 5
   identical runs, averaged over the 80 samples; the program runs --runs
   times, interleaved over the methods, and the table takes each method's
   fastest run. Boards: exact instructions of every phase from the QEMU
   plugin and the estimated cycles (qemu/cycles.py), per sample.
3. The QP's iteration limit (NMPC_QP_ITERATIONS, examples/nmpc_crane/
   nmpc_config.h): gl4 natively in double and on the Cortex-M4F in single
   precision with the limits of LIMITS (0: none), the closed loop's cost and
   constraints beside its largest sample.

  bench/nmpc_report.py --build build [--docs docs] [--work /tmp/irkgen-nmpc] [--runs 3]
"""
import argparse
import json
import math
import os
import platform
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from example_report import ROOT, arguments, cpu_name, finish_figure, run  # noqa: E402
import example_report  # noqa: E402

EXAMPLE = os.path.join(ROOT, "examples", "nmpc_crane")
sys.path.insert(0, EXAMPLE)
import closed_loop  # noqa: E402

METHODS = ["erk4", "gl2", "gl4", "gl6"]
CANDIDATE_STEPS = [1, 2, 3, 4, 5, 8, 10, 16, 20]
ACCURACY = 1e-3
# Thesis Table 6.10: step size (s), integration, condensing, QP, rest, one RTI (us).
THESIS = {"erk4": (0.025, 290, 154, 9, 17, 470), "gl2": (0.01, 266, 131, 9, 14, 420),
          "gl4": (0.05, 161, 142, 9, 8, 320), "gl6": (0.1, 222, 142, 10, 6, 380)}
# (key, board, precision, core, MHz, the part the MHz are of, extra cmake arguments, methods)
BOARDS = [("mps2-an386", "mps2-an386", "single", "Cortex-M4F", 168, "STM32F405, as on the netduinoplus2", [], METHODS),
          ("mps2-an500", "mps2-an500", "double", "Cortex-M7", 216, "STM32F746-class", [], METHODS),
          ("mps2-an505", "mps2-an505", "single", "Cortex-M33", 160, "STM32U5-class", [], ["gl4"]),
          ("mps3-an547", "mps3-an547", "single", "Cortex-M55", 400, "Alif Ensemble-class", [], ["gl4"]),
          ("mps3-an547-nomve", "mps3-an547", "single", "Cortex-M55 without MVE", 400, "Alif Ensemble-class",
           ["-DIRKGEN_M55_MVE=OFF"], ["gl4"])]
X0 = [0.5, 0.1, 0.7, -0.1, 0.5, -0.07, 0.2, -0.3]
U = [0.1, -0.2]


# The controller integrator's options besides method and steps
# (examples/nmpc_crane/CMakeLists.txt).
CONTROLLER_OPTIONS = ("--newton", "1", "--newton-init", "0", "--init", "warm")
# QP iteration limits of the bounded-sample study (0: none, QP_MAX_ITERATIONS).
LIMITS = [0, 8, 6, 5, 4, 3]
DEADLINE = 168e3  # 1 ms at 168 MHz, the Cortex-M4F's


def default_limit():
    """NMPC_QP_ITERATIONS of examples/nmpc_crane/nmpc_config.h."""
    text = open(os.path.join(EXAMPLE, "nmpc_config.h")).read()
    return int(text.split("#define NMPC_QP_ITERATIONS")[1].split()[0])


def driver(irkgen, work, method, steps, options=()):
    out = os.path.join(work, "accuracy", "{}_{}".format(method, steps))
    run([irkgen, os.path.join(ROOT, "models", "crane.irk"), "-o", out, "--method", method, "--steps", str(steps),
         "--horizon", "0.1", "--sens", "none", "--emit-driver", "--prefix", "crane_"] + list(options))
    exe = os.path.join(out, "driver")
    run(["cc", "-O1", "-o", exe, os.path.join(out, "crane_driver.c"), os.path.join(out, "crane_integrator.c"), "-lm"])
    return exe


def trajectory(exe):
    """x at the end of ten chained calls (1 s), or None when a call failed."""
    x, points = list(X0), []
    for call in range(10):
        text = run([exe], input=" ".join(str(v) for v in [0.1 * call] + x + U))
        fields = {l.split()[0]: l.split()[1:] for l in text.splitlines() if l.strip()}
        if int(fields["status"][0]) != 0:
            return None
        x = [float(v) for v in fields["x"]]
        points.append(x)
    return points


def step_sizes(irkgen, work):
    reference = trajectory(driver(irkgen, work, "radau5", 1000))
    rows, chosen = [], {}
    for method in METHODS:
        for steps in CANDIDATE_STEPS:
            points = trajectory(driver(irkgen, work, method, steps, CONTROLLER_OPTIONS))
            error = math.inf if points is None else max(
                abs(a - b) / max(1.0, abs(b)) for p, r in zip(points, reference) for a, b in zip(p, r))
            if not math.isfinite(error):
                error = math.inf
            rows.append((method, steps, error))
            if error <= ACCURACY and method not in chosen:
                chosen[method] = steps
    return rows, chosen


def build(build_dir, work, name, method, steps, precision, board=None, extra=()):
    options = ["-DNMPC_METHOD=" + method, "-DNMPC_STEPS=" + str(steps), "-DNMPC_PRECISION=" + precision]
    if board:
        options.append("-DNMPC_BOARD=" + board)
    return example_report.build(build_dir, work, EXAMPLE, name, options + list(extra), board)


def plot(runs, path):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    setup = runs[0][1]["scenario"]
    limits = setup["limits"]
    for label, r, style in runs:
        t = [s["t"] for s in r["samples"]]
        x = [s["x"] for s in r["samples"]]
        load_x = [v[0] + v[2] * math.sin(v[4]) for v in x]
        load_y = [v[2] * math.cos(v[4]) for v in x]
        axes[0].plot(t, load_x, style, label="load x, " + label)
        axes[0].plot(t, load_y, style, alpha=0.6, label="load depth, " + label)
        axes[1].step(t, [s["u"][0] for s in r["samples"]], style, where="post", label="duT, " + label)
        axes[1].step(t, [s["u"][1] for s in r["samples"]], style, where="post", alpha=0.6, label="duL, " + label)
        axes[2].plot(t, [s["phi_peak"] / limits["phi"] for s in r["samples"]], style,
                     label="|phi| peak / limit, " + label)
        axes[2].plot(t, [abs(v[closed_loop.UT]) / limits["uT"] for v in x], style, alpha=0.6,
                     label="|uT| / limit, " + label)
    change = closed_loop.SAMPLE_TIME * setup["change"]
    reference_t = [0, change, change, closed_loop.SAMPLE_TIME * len(runs[0][1]["samples"])]
    for state, label in ((closed_loop.XT, "reference"), (closed_loop.XL, None)):
        before, after = setup["start"][state], setup["target"][state]
        axes[0].plot(reference_t, [before, before, after, after], "k:", label=label)
    axes[1].axhline(limits["du"], color="k", lw=0.5)
    axes[1].axhline(-limits["du"], color="k", lw=0.5)
    axes[2].axhline(1, color="k", lw=0.5)
    axes[0].set_ylabel("m")
    axes[1].set_ylabel("control rate")
    axes[2].set_ylabel("fraction of the bound")
    axes[2].set_xlabel("t (s)")
    finish_figure(fig, axes, "Crane NMPC, gl4, one real-time iteration per 0.1 s sample", path, plt)


def main():
    args = arguments(__doc__, "/tmp/irkgen-nmpc", 3)
    irkgen = os.path.join(args.build, "generator", "irkgen")
    plugin = os.path.join(args.build, "tests", "qemu", "insn_count.so")
    run(["rm", "-rf", args.work])
    os.makedirs(args.work)

    accuracy_rows, chosen = step_sizes(irkgen, args.work)
    print("steps per sample:", chosen, flush=True)

    native = {m: build(args.build, args.work, "native_" + m, m, chosen[m], "double") for m in METHODS}
    timings = {m: [] for m in METHODS}
    runs = {}
    for _ in range(args.runs):
        for m in METHODS:  # interleaved, so that the machine's drift hits every method alike
            text = run([os.path.join(native[m], "closed_loop")])
            r = closed_loop.parse(text, False)
            timings[m].append(r["timing"])
            runs[m] = r
    native_figures = {}
    for m in METHODS:
        best = min(timings[m], key=lambda t: sum(t[ph]["mean_us"] for ph in closed_loop.PHASES))
        native_figures[m] = best
    boards = {}
    board_runs = {}
    for key, board, precision, core_name, mhz, part, extra, methods in BOARDS:
        machine, core = closed_loop.board_settings(os.path.join(args.work, "prefix", "share", "irkgen", "boards"),
                                                   board)
        for m in methods:
            out = build(args.build, args.work, "{}_{}".format(key, m), m, chosen[m], precision, board, extra)
            ns = argparse.Namespace(output_elf=os.path.join(out, "closed_loop.elf"), machine=machine, core=core,
                                    plugin=plugin, timeout=600)
            code, text, phases = closed_loop.run_qemu(ns)
            if code != 0:
                sys.exit("the {} firmware of {} failed:\n{}".format(board, m, text[-2000:]))
            boards[(key, m)] = closed_loop.phase_figures(phases)
            board_runs[(key, m)] = closed_loop.parse(text, precision == "single")
            print(key, m, "rti cycles", round(boards[(key, m)]["rti"]["mean_cycles"]), flush=True)

    limit_study = {}
    m4_machine, m4_core = closed_loop.board_settings(os.path.join(args.work, "prefix", "share", "irkgen", "boards"),
                                                     "mps2-an386")
    for limit in LIMITS:
        flags = ["-DCMAKE_C_FLAGS=-DNMPC_QP_ITERATIONS={}".format(limit)]
        out = build(args.build, args.work, "limit_native_{}".format(limit), "gl4", chosen["gl4"], "double",
                    extra=flags)
        # A loop with failed real-time iterations exits 1: its output is the figure.
        native_run = closed_loop.parse(subprocess.run([os.path.join(out, "closed_loop")], capture_output=True,
                                                      text=True).stdout, False)
        out = build(args.build, args.work, "limit_m4_{}".format(limit), "gl4", chosen["gl4"], "single",
                    "mps2-an386", flags)
        ns = argparse.Namespace(output_elf=os.path.join(out, "closed_loop.elf"), machine=m4_machine, core=m4_core,
                                plugin=plugin, timeout=600)
        code, text, phases = closed_loop.run_qemu(ns)
        if not phases["integration"]:
            sys.exit("the Cortex-M4F firmware with QP limit {} failed:\n{}".format(limit, text[-2000:]))
        limit_study[limit] = {"native": native_run, "m4": closed_loop.parse(text, True),
                              "cycles": closed_loop.sample_cycles(phases)}
        print("QP limit", limit, "largest sample", round(max(limit_study[limit]["cycles"])), flush=True)

    figures = os.path.join(args.docs, "nmpc")
    os.makedirs(figures, exist_ok=True)
    plot([("double (native)", runs["gl4"], "-"), ("single (Cortex-M4F)", board_runs[("mps2-an386", "gl4")], "--")],
         os.path.join(figures, "closed_loop_gl4.svg"))
    with open(os.path.join(figures, "figures.json"), "w") as f:
        json.dump({"steps": chosen, "native": native_figures,
                   "boards": {"{} {}".format(b, m): v for (b, m), v in boards.items()}}, f, indent=1, sort_keys=True)
    write_doc(args, accuracy_rows, chosen, native_figures, boards, runs, board_runs, limit_study)


def write_limit_study(w, study):
    """The section on the QP's iteration limit (LIMITS)."""
    chosen = default_limit()
    none = closed_loop.metrics(study[0]["native"])["cost"]
    w("## A bounded sample: the QP's iteration limit\n")
    w("The QP of a sample may take at most NMPC_QP_ITERATIONS = {} active-set changes (`nmpc_config.h`; "
      "`nmpc.qp_iterations` at run time). When it reaches them, `qp_solve` returns QP_STATUS_MAX_ITERATIONS with "
      "its last iterate clipped into the bounds and the controller applies it like a solution: a dual active-set "
      "iterate is the minimiser subject to the constraints it has added, so the controls keep every bound on w + dw "
      "(clipped) and every row of uT and phi the QP added. The QP adds the violated rows before the violated "
      "bounds (`qp_problem.rows_first`), so that the changes the limit allows go to the constraints clipping cannot "
      "keep, and among them the farthest from its hyperplane first (the distance, not the slack, which favoured "
      "the bounds and left the uT rows, whose normals are small, to the last changes). A row the QP had not reached "
      "is the plan's, revised at the next sample from the warm start (the previous active set, preferred). The "
      "integrator takes one Newton iteration per step (`CMakeLists.txt`), whose time has no convergence test "
      "and no recovery to vary.\n".format(chosen))
    w("The closed loop of gl4 with each limit (0: none), natively in double precision and on the Cortex-M4F in "
      "single precision, its cost relative to the loop without a limit, the largest violation of a bound by the "
      "plant, the samples whose QP stopped at its limit or failed, and the Cortex-M4F's largest sample:\n")
    w("| QP limit | cost, double | vs no limit | largest violation, double | QPs at the limit | failed RTIs | "
      "cost, Cortex-M4F | largest violation, Cortex-M4F | largest sample, cycles | µs at 168 MHz | "
      "samples over 1 ms |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for limit in LIMITS:
        r = study[limit]
        d, m = closed_loop.metrics(r["native"]), closed_loop.metrics(r["m4"])
        w("| {}{} | {:.4f} | {:+.2f}% | {:.2g} | {} | {} | {:.4f} | {:.2g} | {:.0f} | {:.0f} | {} |".format(
            limit if limit else "none", " (default)" if limit == chosen else "", d["cost"],
            100 * (d["cost"] / none - 1), d["violation"], r["native"]["limited"], r["native"]["failures"],
            m["cost"], m["violation"], max(r["cycles"]), max(r["cycles"]) / 168, sum(
                1 for c in r["cycles"] if c > DEADLINE)))
    r = study[chosen]
    largest = max(r["cycles"])
    w("\nWith the default limit the Cortex-M4F's largest sample takes {:.0f} estimated cycles, {:.0f} µs at "
      "168 MHz: {} (ctest checks every sample against 168000 cycles, `qemu.mps2-an386.nmpc_crane`). The closed "
      "loop's cost in double precision is {:+.2f}% of the loop without a limit.\n".format(
          largest, largest / 168, "every one of the 80 samples within 1 ms" if largest <= DEADLINE else
          "{} samples over 1 ms".format(sum(1 for c in r["cycles"] if c > DEADLINE)),
          100 * (closed_loop.metrics(r["native"])["cost"] / none - 1)))


def write_doc(args, accuracy_rows, chosen, native, boards, runs, board_runs, limit_study):
    limits = runs["gl4"]["scenario"]["limits"]
    cpu = cpu_name()
    out = []
    w = out.append
    w("# NMPC of the crane with an irkgen integrator (thesis section 6.8)\n")
    w("Written by `scripts/nmpc.sh` (bench/nmpc_report.py) on {} ({} cores, {}); do not edit by hand. "
      "The example is `examples/nmpc_crane/`: one real-time iteration (RTI) per 0.1 s sample, Gauss-Newton on the "
      "least-squares objective of thesis eq. 6.11 over 10 shooting intervals (1 s), single shooting with the "
      "integrator's sensitivities, condensed to a dense QP in the 20 control increments and solved by the "
      "example's Goldfarb-Idnani dual active-set solver (`qp.c`) with at most {} active-set changes per sample. "
      "Bounds: |duT|, |duL| <= {}, |uT| <= {}, "
      "|phi| <= {} rad (the OCP keeps 0.001 rad of back-off, `nmpc.h`). The closed loop starts at rest and moves "
      "the load's reference by 1 m sideways and 0.2 m up at t = 0.5 s; the plant is a radau5 integrator of the "
      "same model with 100 steps per sample.\n".format(
          cpu, os.cpu_count(), platform.system(), default_limit(), limits["du"], limits["uT"], limits["phi"]))
    w("## Step sizes\n")
    w("The fewest steps per 0.1 s sample with a horizon error of at most {:g} (ten chained calls from the thesis's "
      "crane state x0 = ({}) with u = ({}), largest state error relative to max(1, |x|), against radau5 with 1000 "
      "steps per sample):\n".format(ACCURACY, ", ".join(str(v) for v in X0), ", ".join(str(v) for v in U)))
    w("| method | " + " | ".join("{} steps".format(n) for n in CANDIDATE_STEPS) + " | chosen step | thesis |")
    w("| --- " * (len(CANDIDATE_STEPS) + 3) + "|")
    for m in METHODS:
        errors = {n: e for mm, n, e in accuracy_rows if mm == m}
        w("| {} | ".format(m) + " | ".join("{:.1e}".format(errors[n]) if math.isfinite(errors[n]) else "fails"
                                           for n in CANDIDATE_STEPS) +
          " | {:g} s | {:g} s |".format(0.1 / chosen[m], THESIS[m][0]))
    same = [m for m in METHODS if abs(0.1 / chosen[m] - THESIS[m][0]) < 1e-12]
    other = ["{} {:g} s".format(m, 0.1 / chosen[m]) for m in METHODS if m not in same]
    w("\nThe same step as the thesis for {}{}. The thesis does not publish its accuracy measure; this one is the "
      "open-loop prediction over the horizon.\n".format(
          ", ".join(same) if same else "no method", "; a different one for " + ", ".join(other) if other else ""))
    w("## Table 6.10: time per real-time iteration\n")
    w("Native, double precision, µs (mean over the 80 samples of the closed loop; each sample's fastest of 5 "
      "identical runs; the fastest of {} interleaved program runs), beside the thesis's figures (Intel P8600 at "
      "2.4 GHz, 2012):\n".format(args.runs))
    w("| method | step | integration | condensing | QP | rest | one RTI | thesis: integration / condensing / QP / "
      "rest / RTI | speed-up |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for m in METHODS:
        t = native[m]
        total = sum(t[ph]["mean_us"] for ph in closed_loop.PHASES)
        th = THESIS[m]
        w("| {} | {:g} s | {:.1f} | {:.1f} | {:.1f} | {:.2f} | **{:.1f}** | {} / {} / {} / {} / {} | {:.1f}x |".format(
            m, 0.1 / chosen[m], t["integration"]["mean_us"], t["condensing"]["mean_us"], t["qp"]["mean_us"],
            t["rest"]["mean_us"], total, th[1], th[2], th[3], th[4], th[5], th[5] / total))
    w("\nThe largest QP time of a sample (gl4): {:.1f} µs, in the samples with the most active constraints.\n".format(
        native["gl4"]["qp"]["max_us"]))
    for key, board, precision, core_name, mhz, part, extra, methods in BOARDS:
        w("### {} ({}, {} precision{})\n".format(core_name, board, precision,
                                                  ", " + " ".join(extra) if extra else ""))
        w("Exact instructions per RTI from the QEMU plugin and estimated cycles (qemu/cycles.py: issue cycles per "
          "instruction from the core's manual, no pipeline or memory model), mean over the 80 samples and the largest "
          "sample; "
          "µs at {} MHz ({}):\n".format(mhz, part))
        w("| method | integration | condensing | QP | rest | instructions | cycles, mean | cycles, largest | µs, mean "
          "| µs, largest |")
        w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for m in methods:
            f = boards[(key, m)]
            w("| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} |".format(
                m, f["integration"]["mean_cycles"], f["condensing"]["mean_cycles"], f["qp"]["mean_cycles"],
                f["rest"]["mean_cycles"], f["rti"]["mean_instructions"], f["rti"]["mean_cycles"],
                f["rti"]["max_cycles"], f["rti"]["mean_cycles"] / mhz, f["rti"]["max_cycles"] / mhz))
        f = boards[(key, "gl4")]
        share = {ph: 100 * f[ph]["mean_cycles"] / f["rti"]["mean_cycles"] for ph in closed_loop.PHASES}
        w("\n(The phase columns are estimated cycles.) With gl4 the mean RTI is {:.0f}% integration, {:.0f}% "
          "condensing and {:.0f}% QP; the integration alone, {:.0f} cycles, is {:.2f} ms at {} MHz.\n".format(
              share["integration"], share["condensing"], share["qp"], f["integration"]["mean_cycles"],
              f["integration"]["mean_cycles"] / mhz / 1000, mhz))
    t = native["gl4"]
    total = sum(t[ph]["mean_us"] for ph in closed_loop.PHASES)
    m4 = boards[("mps2-an386", "gl4")]
    w("## What dominates\n")
    budget = 168e3  # 1 ms at 168 MHz
    gap = m4["rti"]["mean_cycles"] - budget
    phases = [("integration", m4["integration"]["mean_cycles"]), ("condensing", m4["condensing"]["mean_cycles"]),
              ("QP", m4["qp"]["mean_cycles"])]
    if gap <= 0:
        verdict = "The mean RTI fits within 1 ms at 168 MHz (168000 cycles)."
    else:
        smaller = [name for name, cycles in phases if cycles < gap]
        verdict = ("Within 1 ms at 168 MHz (168000 cycles) the mean RTI would need {:.0f} fewer cycles ({:.0f}% of "
                   "it){}.".format(gap, 100 * gap / m4["rti"]["mean_cycles"],
                                   ": more than the {} take{} alone".format(" or the ".join(smaller),
                                                                           "s" if len(smaller) == 1 else "")
                                   if smaller else ""))
    w("Natively, one gl4 RTI takes {:.1f} µs, {:.1f} times less than the thesis's 320 µs: {:.0f}% integration "
      "(the ten integrator calls with their sensitivities, {:.2f} µs per call), {:.0f}% condensing, {:.0f}% QP. On "
      "the Cortex-M4F the mean gl4 RTI is {:.0f} estimated cycles, {:.2f} ms at 168 MHz, and the largest {:.2f} ms: "
      "the integration takes {:.0f} cycles ({:.2f} ms, {:.0f} per call), the condensing {:.0f} and the QP {:.0f} on "
      "average ({:.0f} in the samples with the most active constraints). {}\n".format(
          total, 320 / total, 100 * t["integration"]["mean_us"] / total, t["integration"]["mean_us"] / 10,
          100 * t["condensing"]["mean_us"] / total, 100 * t["qp"]["mean_us"] / total, m4["rti"]["mean_cycles"],
          m4["rti"]["mean_cycles"] / 168e3, m4["rti"]["max_cycles"] / 168e3, m4["integration"]["mean_cycles"],
          m4["integration"]["mean_cycles"] / 168e3, m4["integration"]["mean_cycles"] / 10,
          m4["condensing"]["mean_cycles"], m4["qp"]["mean_cycles"], m4["qp"]["max_cycles"], verdict))
    write_limit_study(w, limit_study)
    w("## Closed loop\n")
    w("Closed-loop cost (the sum over the 80 samples of |x - xref|^2_Q + |u|^2_R with the OCP's weights), the "
      "largest violation of a bound by the plant (at its 10 checks per sample; 0: never exceeded), the load's final "
      "distance from its reference, and the samples whose QP had an active constraint:\n")
    w("| method | build | cost | largest violation | final distance | samples with active constraints |")
    w("| --- | --- | --- | --- | --- | --- |")
    for m in METHODS:
        for label, r in (("native double", runs[m]), ("Cortex-M4F single", board_runs[("mps2-an386", m)]),
                         ("Cortex-M7 double", board_runs[("mps2-an500", m)])):
            k = closed_loop.metrics(r)
            w("| {} | {} | {:.4f} | {:.2g} | {:.2g} | {} |".format(m, label, k["cost"], k["violation"],
                                                                 k["final_distance"], k["active_samples"]))
    w("\nSingle against double precision (gl4): the largest plant-state difference of the Cortex-M4F loop from the "
      "native double loop, relative to each state's range, is {:.2g} (tests bound it by 1e-2); the Cortex-M7 "
      "double loop differs from the native one by {:.2g} (tests: 1e-9).\n".format(
          closed_loop.largest_difference(board_runs[("mps2-an386", "gl4")], runs["gl4"]),
          closed_loop.largest_difference(board_runs[("mps2-an500", "gl4")], runs["gl4"])))
    w("![closed loop, gl4](nmpc/closed_loop_gl4.svg)\n")
    with open(os.path.join(args.docs, "NMPC.md"), "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
