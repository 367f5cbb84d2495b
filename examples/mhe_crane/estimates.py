#!/usr/bin/env python3
"""Reads the output of the crane estimators (estimate.c) and of the closed
loop with the estimator (closed_loop.c), natively or from a firmware under
QEMU, and checks them.

  estimates.py rmse OUTPUT_FILE [--single] [--against OUTPUT_FILE --bound B] [--as-good-as OUTPUT_FILE --within F]
  estimates.py loop OUTPUT_FILE [--single] [--tolerance T]
  estimates.py qemu ELF --board B --boards-dir DIR --plugin SO --output OUTPUT_FILE [--phases JSON]

`rmse` prints the estimation error per state group (the root mean square of
estimate minus truth from sample SETTLE on, when the window is full) and
fails when an iteration failed; with --against, when an estimate differs
from the other run's (another build of the same estimator) by more than B
relative to the state's range; with --as-good-as, when an error is more than
F (a fraction) above the other estimator's in a state group (continuous
output against the brute force: the same estimator up to the integration's
accuracy, which a wrong output sensitivity would not be). `loop` prints the closed loops' tracking cost
(true-state and estimate-fed), the largest violation of the control bounds
and the largest |phi|, and fails when an iteration failed or the estimate-fed
loop violates a control bound by more than T. `qemu` runs a firmware with the
instruction-count plugin (the estimator's and the NMPC's regions, mhe.h,
closed_loop.c) and prints the mean and largest instructions and estimated
cycles per sample and phase.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "nmpc_crane"))
import closed_loop  # noqa: E402

NX = 8
GROUPS = [("positions xT, xL", (0, 2)), ("velocities vT, vL", (1, 3)), ("angle phi", (4,)), ("rate omega", (5,)),
          ("set points uT, uL", (6, 7))]
SETTLE = 10  # samples until the window is full


def parse(text, single):
    """{'config': {...}, 'samples': [{'x', 'estimate', 'status'}], 'ok': bool} from estimate.c's output, or
    {'scenario', 'true': [...], 'estimated': [...]} from closed_loop.c's."""
    out = {"samples": [], "true": [], "estimated": [], "ok": "ok" in text.split()}
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "config":
            v = closed_loop.decode(f[1:], single)
            out["config"] = {"steps": int(v[0]), "points": int(v[1]), "averaged": int(v[2]), "window": int(v[3]),
                             "high_rate": int(v[4]), "ram": int(v[5])}
        elif f[0] == "sample":
            v = closed_loop.decode(f[1:], single)
            out["samples"].append({"x": v[:NX], "estimate": v[NX:2 * NX], "status": int(v[2 * NX])})
        elif f[0] == "scenario":
            out["scenario"] = closed_loop.scenario(closed_loop.decode(f[1:], single))
        elif f[0] in ("true", "estimated"):
            v = closed_loop.decode(f[1:], single)
            out[f[0]].append({"t": closed_loop.SAMPLE_TIME * len(out[f[0]]), "x": v[:NX], "u": v[NX:NX + 2],
                              "phi_peak": v[NX + 2], "estimate": v[NX + 3:], "active": 0})
    return out


def rmse(run):
    """{group: root mean square estimation error} over the samples from SETTLE on."""
    samples = run["samples"][SETTLE:]
    result = {}
    for name, states in GROUPS:
        squares = [(s["estimate"][i] - s["x"][i]) ** 2 for s in samples for i in states]
        result[name] = math.sqrt(sum(squares) / len(squares))
    return result


def loop_metrics(run):
    """The closed_loop.py metrics of both loops and the largest |phi| of the plant in each."""
    figures = {}
    for key in ("true", "estimated"):
        r = {"scenario": run["scenario"], "samples": run[key]}
        m = closed_loop.metrics(r)
        m["phi_peak"] = max(s["phi_peak"] for s in run[key])
        m["du_violation"] = max(max(abs(u) for u in s["u"]) for s in run[key]) - run["scenario"]["limits"]["du"]
        figures[key] = m
    return figures


def phases_of(regions, samples, closed, core):
    """Per sample [integration, linear algebra, nmpc] (instructions, estimated cycles) from the plugin's regions:
    the NMPC's one (closed loop), then the estimator's two (mhe.h)."""
    out, r = [], 1
    for _ in range(samples):
        figures = {"integration": [0, 0], "linear_algebra": [0, 0], "nmpc": [0, 0]}
        for name in (["nmpc"] if closed else []) + ["integration", "linear_algebra"]:
            instructions, histogram = closed_loop.qemu_run.net_region(regions, r)
            figures[name][0] += instructions
            figures[name][1] += closed_loop.cycles.estimate(histogram, core)
            r += 1
        out.append(figures)
    return out


def run_qemu(args):
    """Runs the firmware; returns (exit status, output, per-sample phase figures)."""
    code, output, regions = closed_loop.qemu_run.run_qemu(args, args.output_elf,
                                                          closed_loop.qemu_run.symbols(args.output_elf))
    single = args.single
    run = parse(output, single)
    closed = bool(run["estimated"])
    samples = len(run["estimated"]) if closed else len(run["samples"])
    per_sample = phases_of(regions, samples, closed, args.core) if 0 in regions and samples else []
    return code, output, per_sample


def summary(per_sample):
    """{phase: {mean_cycles, max_cycles, mean_instructions}} and the whole sample's."""
    figures = {}
    for name in ("integration", "linear_algebra", "nmpc", "total"):
        values = [(sum(v[0] for v in s.values()), sum(v[1] for v in s.values())) if name == "total" else s[name]
                  for s in per_sample]
        figures[name] = {"mean_instructions": sum(v[0] for v in values) / len(values),
                         "mean_cycles": sum(v[1] for v in values) / len(values),
                         "max_cycles": max(v[1] for v in values)}
    return figures


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("command", choices=("rmse", "loop", "qemu"))
    p.add_argument("output", help="the program's output (for qemu: the ELF)")
    p.add_argument("--single", action="store_true")
    p.add_argument("--against")
    p.add_argument("--bound", type=float, default=1e-9)
    p.add_argument("--as-good-as")
    p.add_argument("--within", type=float, default=0.1)
    p.add_argument("--tolerance", type=float, default=1e-6)
    p.add_argument("--board")
    p.add_argument("--boards-dir")
    p.add_argument("--plugin")
    p.add_argument("--output", dest="output_file")
    p.add_argument("--phases")
    p.add_argument("--timeout", type=float, default=300)
    args = p.parse_args()
    if args.command == "qemu":
        args.output_elf = args.output
        args.machine, args.core = closed_loop.board_settings(args.boards_dir, args.board)
        code, output, per_sample = run_qemu(args)
        with open(args.output_file, "w") as f:
            f.write(output)
        if code != 0 or not per_sample:
            sys.exit("FAIL: the firmware exited with {}\n{}".format(code, output[-2000:]))
        figures = summary(per_sample)
        for name, f in figures.items():
            print("{:15s} instructions {:9.0f}  cycles mean {:9.0f} max {:9.0f}".format(
                name, f["mean_instructions"], f["mean_cycles"], f["max_cycles"]))
        if args.phases:
            with open(args.phases, "w") as f:
                json.dump({"summary": figures, "samples": per_sample}, f)
        return
    run = parse(open(args.output).read(), args.single)
    problems = []
    if not run["ok"]:
        problems.append("an iteration failed")
    if args.command == "rmse":
        if len(run["samples"]) <= SETTLE:
            sys.exit("FAIL: {} samples".format(len(run["samples"])))
        errors = rmse(run)
        for name, value in errors.items():
            print("rmse {:20s} {:.3g}".format(name, value))
        if args.as_good_as:
            other = rmse(parse(open(args.as_good_as).read(), args.single))
            for name, value in errors.items():
                if value > (1 + args.within) * other[name]:
                    problems.append("the {} error {:.3g} is more than {:.0%} above {}'s {:.3g}".format(
                        name, value, args.within, os.path.basename(args.as_good_as), other[name]))
        if args.against:
            other = parse(open(args.against).read(), False)
            largest = 0.0
            for i in range(NX):
                scale = max(1.0, max(abs(s["x"][i]) for s in other["samples"]))
                largest = max(largest, max(abs(a["estimate"][i] - b["estimate"][i])
                                           for a, b in zip(run["samples"], other["samples"])) / scale)
            print("largest relative estimate difference from {}: {:.3g} (bound {:.3g})".format(
                os.path.basename(args.against), largest, args.bound))
            if largest > args.bound or len(run["samples"]) != len(other["samples"]):
                problems.append("the estimates differ from {} by {:.3g}".format(args.against, largest))
    else:
        figures = loop_metrics(run)
        for key, m in figures.items():
            print("{:9s} cost {:.4f} largest control violation {:.3g} largest |phi| {:.4f} final distance {:.3g}".format(
                key, m["cost"], m["du_violation"], m["phi_peak"], m["final_distance"]))
        if figures["estimated"]["du_violation"] > args.tolerance:
            problems.append("a control bound is violated by {:.3g}".format(figures["estimated"]["du_violation"]))
    if problems:
        sys.exit("FAIL: " + "; ".join(problems))
    print("ok")


if __name__ == "__main__":
    main()
