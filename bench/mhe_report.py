#!/usr/bin/env python3
"""Writes docs/MHE.md and docs/mhe/: the crane MHE of examples/mhe_crane with
multi-rate measurements (thesis chapters 1 and 5).

1. The three estimators (continuous output, averaged, brute force) on the
   same simulated data: estimation error per state group (native double),
   the cost of one MHE iteration natively (wall clock: each program --runs
   times, interleaved, the fastest run of each) and on the Cortex-M4F
   (single) and Cortex-M7 (double) under QEMU (exact instructions, estimated
   cycles of qemu/cycles.py), split into integration and linear algebra;
   flash (the estimator's and its integrator's objects) and RAM (the mhe
   struct).
2. The crane NMPC of examples/nmpc_crane fed by the continuous-output
   estimator against the loop with the true state: tracking cost, control
   bounds, the cable angle, and one sample's cost (MHE + NMPC) on the M4F.

  bench/mhe_report.py --build build [--docs docs] [--work /tmp/irkgen-mhe] [--runs 5]
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from example_report import ROOT, arguments, cpu_name, finish_figure, run  # noqa: E402
import example_report  # noqa: E402

EXAMPLE = os.path.join(ROOT, "examples", "mhe_crane")
sys.path.insert(0, EXAMPLE)
import estimates  # noqa: E402

ESTIMATORS = [("continuous", "(a) continuous output", "estimate_continuous"),
              ("averaged", "(b) averaged", "estimate_averaged"),
              ("brute_force", "(c) brute force", "estimate_brute_force")]
# (key, board, precision, core, MHz)
BOARDS = [("m4", "mps2-an386", "single", "Cortex-M4F", 168), ("m7", "mps2-an500", "double", "Cortex-M7", 216)]
OBSERVED = ("angle phi", "rate omega")  # the groups the gyro observes
XT, XL, PHI, OMEGA = 0, 2, 4, 5


def build(build_dir, work, name, precision, board=None):
    options = ["-DMHE_PRECISION=" + precision] + (["-DMHE_BOARD=" + board] if board else [])
    return example_report.build(build_dir, work, EXAMPLE, name, options, board)


def native_timing(text):
    figures = {}
    for line in text.splitlines():
        f = line.split()
        if f and f[0] == "timing":
            figures[f[1]] = float(f[3])
    return figures


def flash(out, program):
    """Text bytes of the estimator's object and of its integrator library (arm-none-eabi-size)."""
    library = {"estimate_continuous": "continuous_integrator", "estimate_averaged": "averaged_integrator",
               "estimate_brute_force": "brute_force_integrator"}[program]
    objects = [os.path.join(out, "CMakeFiles", program + ".dir", "mhe.c.obj"),
               os.path.join(out, "lib{}.a".format(library))]
    total = 0
    for line in run(["arm-none-eabi-size", "-t"] + objects).splitlines():
        if line.strip().endswith("(TOTALS)"):
            total = int(line.split()[0])
    return total


def plot(runs, loop, path):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for key, label, style in (("continuous", "(a) continuous output", "-"), ("averaged", "(b) averaged", "--")):
        samples = runs[key]["samples"]
        t = [0.1 * (k + 1) for k in range(len(samples))]
        axes[0].plot(t, [s["estimate"][PHI] for s in samples], style, label="phi, " + label)
        axes[1].plot(t, [s["estimate"][OMEGA] for s in samples], style, label="omega, " + label)
    samples = runs["continuous"]["samples"]
    t = [0.1 * (k + 1) for k in range(len(samples))]
    axes[0].plot(t, [s["x"][PHI] for s in samples], "k:", label="phi, truth")
    axes[1].plot(t, [s["x"][OMEGA] for s in samples], "k:", label="omega, truth")
    for key, label, style in (("true", "NMPC on the true state", "-"), ("estimated", "NMPC on (a)'s estimate", "--")):
        samples = loop[key]
        t = [0.1 * k for k in range(len(samples))]
        axes[2].plot(t, [s["x"][XT] + s["x"][XL] * math.sin(s["x"][PHI]) for s in samples], style,
                     label="load x, " + label)
    axes[0].set_ylabel("rad")
    axes[1].set_ylabel("rad/s")
    axes[2].set_ylabel("m")
    axes[2].set_xlabel("t (s)")
    finish_figure(fig, axes, "Crane MHE: estimates of the open-loop run (top), closed loop with the estimator (bottom)",
                  path, plt)


def main():
    args = arguments(__doc__, "/tmp/irkgen-mhe", 5)
    plugin = os.path.join(args.build, "tests", "qemu", "insn_count.so")
    run(["rm", "-rf", args.work])
    os.makedirs(args.work)

    native = build(args.build, args.work, "native", "double")
    runs, timing, rounds = {}, {key: None for key, _, _ in ESTIMATORS}, []
    for _ in range(args.runs):  # interleaved, so that the machine's drift hits every estimator alike
        round_total = {}
        for key, _, program in ESTIMATORS:
            text = run([os.path.join(native, program)])
            runs[key] = estimates.parse(text, False)
            t = native_timing(text)
            round_total[key] = t["integration"] + t["linear_algebra"]
            if timing[key] is None or round_total[key] < sum(timing[key].values()):
                timing[key] = {name: t[name] for name in ("integration", "linear_algebra")}
        rounds.append(round_total)
    loop = estimates.parse(run([os.path.join(native, "closed_loop")]), False)

    boards = {}
    for key, board, precision, core, mhz in BOARDS:
        out = build(args.build, args.work, key, precision, board)
        machine, core_name = estimates.closed_loop.board_settings(
            os.path.join(args.work, "prefix", "share", "irkgen", "boards"), board)
        for program in [e[2] for e in ESTIMATORS] + ["closed_loop"]:
            ns = argparse.Namespace(output_elf=os.path.join(out, program + ".elf"), machine=machine, core=core_name,
                                    plugin=plugin, timeout=600, single=precision == "single")
            code, text, per_sample = estimates.run_qemu(ns)
            if code != 0 or not per_sample:
                sys.exit("the {} firmware {} failed:\n{}".format(board, program, text[-2000:]))
            entry = {"phases": estimates.summary(per_sample), "samples": per_sample,
                     "run": estimates.parse(text, precision == "single")}
            if program != "closed_loop":
                entry["flash"] = flash(out, program)
            boards[(key, program)] = entry
            print(board, program, "largest", round(entry["phases"]["total"]["max_cycles"]), flush=True)

    figures = os.path.join(args.docs, "mhe")
    os.makedirs(figures, exist_ok=True)
    plot(runs, loop, os.path.join(figures, "estimates.svg"))
    with open(os.path.join(figures, "figures.json"), "w") as f:
        json.dump({"native_us": timing, "native_rounds_us": rounds, "rmse": {key: estimates.rmse(runs[key]) for key in runs},
                   "boards": {"{} {}".format(*k): v["phases"] for k, v in boards.items()}}, f, indent=1,
                  sort_keys=True)
    write_doc(args, runs, timing, rounds, loop, boards)


def write_doc(args, runs, timing, rounds, loop, boards):
    cpu = cpu_name()
    config = runs["continuous"]["config"]
    out = []
    w = out.append
    w("# Moving horizon estimation of the crane with multi-rate measurements\n")
    w("Written by `scripts/mhe.sh` (bench/mhe_report.py) on {} ({} cores); do not edit by hand. The example is "
      "`examples/mhe_crane/` (thesis chapters 1 and 5, Figure 1.1): a Gauss-Newton real-time iteration MHE of the "
      "crane over {} intervals of 0.1 s, whose unknowns are the window's start state and two disturbance "
      "accelerations (trolley, cable) per interval (`models/crane_mhe.irk`, as controls). Sensors: a rate gyro on "
      "the hook at {} samples per interval ({:.0f} Hz, {} in the window), encoders of the trolley and the cable, a "
      "camera's cable angle and the drives' set points at the interval ends (10 Hz). The arrival cost is a fixed "
      "weight centred on the previous window's estimate of its second node (a prior whose covariance is not "
      "propagated); the Gauss-Newton step is an LQ problem in the intervals' state and disturbance steps, solved by "
      "a backward Riccati recursion. The truth is a radau5 plant with disturbances that change every 20 ms (the "
      "estimator has one value per 100 ms: model mismatch) and seeded sensor noise; the set points follow pulses "
      "that swing the load and move the cable.\n".format(cpu, os.cpu_count(), config["window"],
                                                         config["high_rate"], 10 * config["high_rate"],
                                                         config["window"] * config["high_rate"]))
    w("The three estimators differ only in how the gyro enters:\n")
    w("- (a) **continuous output**: one integrator call of two gl4 steps per interval; the output group `gyro` "
      "predicts every sample, with its sensitivities (thesis Alg. 5.1-5.2).")
    w("- (b) **averaged**: the same integrator predicts the gyro at the interval's end only, against the average "
      "of the interval's samples.")
    w("- (c) **brute force**: one integrator call of one step per gyro sample (25 per interval), the gyro being the "
      "state omega at each call's end, the calls' sensitivities chained over the interval.\n")
    w("## Estimation error\n")
    w("Root mean square of estimate minus truth over the samples after the window has filled (native, double):\n")
    rmse = {key: estimates.rmse(runs[key]) for key in runs}
    groups = [name for name, _ in estimates.GROUPS]
    w("| estimator | " + " | ".join(groups) + " |")
    w("| --- " * (len(groups) + 1) + "|")
    for key, label, _ in ESTIMATORS:
        w("| {} | ".format(label) + " | ".join("{:.3g}".format(rmse[key][g]) for g in groups) + " |")
    w("| (a) / (c) | " + " | ".join("{:.3f}".format(rmse["continuous"][g] / rmse["brute_force"][g])
                                     for g in groups) + " |")
    w("| (a) / (b) | " + " | ".join("{:.3f}".format(rmse["continuous"][g] / rmse["averaged"][g]) for g in groups) +
      " |\n")
    worst_c = max(abs(rmse["continuous"][g] / rmse["brute_force"][g] - 1) for g in groups)
    worst_b = max(rmse["continuous"][g] / rmse["averaged"][g] for g in OBSERVED)
    w("Continuous output estimates as well as the brute force: every group within {:.1%} of its error. On the "
      "states the gyro observes (phi, omega) its error is at most {:.2f}x the averaged estimator's: the average of "
      "a swinging pendulum's rate over 0.1 s is not its value at the interval's end.\n".format(worst_c, worst_b))
    w("## Cost of one MHE iteration\n")
    w("Natively (double, µs per iteration, mean over the 80 samples, the fastest of {} interleaved runs):\n".format(
        args.runs))
    w("| estimator | integration | linear algebra | one iteration | vs (c) |")
    w("| --- | --- | --- | --- | --- |")
    total = {key: sum(timing[key].values()) for key in timing}
    for key, label, _ in ESTIMATORS:
        w("| {} | {:.1f} | {:.1f} | **{:.1f}** | {:.2f} |".format(label, timing[key]["integration"],
                                                              timing[key]["linear_algebra"], total[key],
                                                              total[key] / total["brute_force"]))
    ratios = sorted(r["continuous"] / r["brute_force"] for r in rounds)
    w("\n(a) against (c) within each round of the interleaved runs: median {:.2f}, from {:.2f} to {:.2f} over the "
      "{} rounds.\n".format(ratios[len(ratios) // 2], ratios[0], ratios[-1], len(ratios)))
    w("Integration includes (c)'s chaining of its calls' sensitivities; linear algebra is the folding of the "
      "gyro samples into the intervals' costs, the Riccati recursion and the update.\n")
    for key, board, precision, core, mhz in BOARDS:
        w("### {} ({}, {} precision)\n".format(core, board, precision))
        w("Exact instructions from the QEMU plugin and estimated cycles (qemu/cycles.py), mean over the 80 samples "
          "and the largest; µs at {} MHz; flash: the estimator's and its integrator's text; RAM: the mhe "
          "struct:\n".format(mhz))
        w("| estimator | integration, cycles | linear algebra, cycles | instructions | cycles, mean | cycles, "
          "largest | µs, largest | vs (c) | flash, bytes | RAM, bytes |")
        w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        reference = boards[(key, "estimate_brute_force")]["phases"]["total"]["mean_cycles"]
        for e_key, label, program in ESTIMATORS:
            entry = boards[(key, program)]
            ph = entry["phases"]
            w("| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.2f} | {} | {} |".format(
                label, ph["integration"]["mean_cycles"], ph["linear_algebra"]["mean_cycles"],
                ph["total"]["mean_instructions"], ph["total"]["mean_cycles"], ph["total"]["max_cycles"],
                ph["total"]["max_cycles"] / mhz, ph["total"]["mean_cycles"] / reference, entry["flash"],
                entry["run"]["config"]["ram"]))
        w("")
    m4 = boards[("m4", "estimate_continuous")]["phases"]["total"]["max_cycles"]
    w("One iteration of (a) on the Cortex-M4F at 168 MHz takes at most {:.2f} ms with {} gyro samples in the "
      "window.\n".format(m4 / 168e3, config["window"] * config["high_rate"]))
    w("## Estimation-based feedback: the NMPC fed by the MHE\n")
    w("The crane NMPC of `examples/nmpc_crane` (docs/NMPC.md) with the same reference change, on the disturbed "
      "plant, once fed with the true state and once with (a)'s estimate (the same disturbances): tracking cost "
      "(closed_loop.py's), the largest control rate beyond its bound, the largest |phi| of the plant against its "
      "bound {:g}, the load's final distance from its reference:\n".format(loop["scenario"]["limits"]["phi"]))
    w("| build | feedback | cost | vs true state | control bound violation | largest \\|phi\\| / bound | final distance |")
    w("| --- | --- | --- | --- | --- | --- | --- |")
    for label, r in (("native double", loop), ("Cortex-M4F single", boards[("m4", "closed_loop")]["run"]),
                     ("Cortex-M7 double", boards[("m7", "closed_loop")]["run"])):
        m = estimates.loop_metrics(r)
        for feedback in ("true", "estimated"):
            f = m[feedback]
            w("| {} | {} | {:.4f} | {:+.2f}% | {:.2g} | {:.3f} | {:.2g} |".format(
                label, "true state" if feedback == "true" else "MHE (a)", f["cost"],
                100 * (f["cost"] / m["true"]["cost"] - 1), max(0.0, f["du_violation"]),
                f["phi_peak"] / r["scenario"]["limits"]["phi"], f["final_distance"]))
    ph = boards[("m4", "closed_loop")]["phases"]
    mhe_largest = max(s["integration"][1] + s["linear_algebra"][1] for s in boards[("m4", "closed_loop")]["samples"])
    w("\nOn the Cortex-M4F (single) one sample of the estimator-fed loop, MHE and NMPC, takes {:.0f} estimated "
      "cycles on average and at most {:.0f} ({:.2f} ms at 168 MHz): the NMPC's real-time iteration at most {:.0f}, "
      "the MHE at most {:.0f}.\n".format(ph["total"]["mean_cycles"], ph["total"]["max_cycles"],
                                          ph["total"]["max_cycles"] / 168e3, ph["nmpc"]["max_cycles"], mhe_largest))
    w("![estimates and closed loop](mhe/estimates.svg)\n")
    with open(os.path.join(args.docs, "MHE.md"), "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
