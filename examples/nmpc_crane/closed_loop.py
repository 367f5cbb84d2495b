#!/usr/bin/env python3
"""Reads the output of the crane NMPC's closed loop (closed_loop.c), natively
or from a firmware under QEMU, and checks it.

  closed_loop.py summary OUTPUT_FILE [--single]
  closed_loop.py check OUTPUT_FILE [--single] [--save JSON] [--against JSON --bound B]
  closed_loop.py qemu ELF --board B --boards-dir DIR --plugin SO --output OUTPUT_FILE [--phases JSON]
                 [--deadline CYCLES]

`qemu` runs a firmware build of the closed loop under qemu-system-arm (the
QEMU machine and the core's timings from DIR/B/board.cmake, e.g. the installed
package's share/irkgen/boards) with the instruction-count plugin, writes the firmware's output to OUTPUT_FILE and
prints, per phase of the real-time iteration (closed_loop.c marks each as one
region), the mean and largest instructions and estimated cycles (qemu/cycles.py)
over the samples; with --deadline it fails when a sample's real-time iteration
takes more estimated cycles than CYCLES (1 ms at the core's clock, say).

`check` fails unless every real-time iteration succeeded, the plant kept
every constraint of the OCP (controls, |uT|, |phi| at every plant call) within
the tolerance, and the load ends within 1e-2 of its reference; with --against,
the largest difference of the plant states from the saved trajectory (another
build, e.g. the native double one), relative to each state's range, must be
within B.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "qemu"))
import cycles  # noqa: E402
import run as qemu_run  # noqa: E402

NX, NU = 8, 2
XT, VT, XL, VL, PHI, OMEGA, UT, UL = range(NX)
SAMPLE_TIME = 0.1


def decode(words, single):
    return qemu_run.decode(words, 4 if single else 8)


def scenario(values):
    """The program's "scenario" line (closed_loop.c, print_scenario)."""
    return {"limits": {"du": values[0], "uT": values[1], "phi": values[2]}, "change": int(values[3]),
            "start": values[4:4 + NX], "target": values[4 + NX:4 + 2 * NX], "Q": values[4 + 2 * NX:4 + 3 * NX],
            "R": values[4 + 3 * NX:4 + 3 * NX + NU]}


def parse(text, single):
    """{'scenario': {...}, 'samples': [{'t', 'x', 'u', 'phi_peak', 'active'}], 'failures': n, 'limited': n,
    'ok': bool, 'timing': {...}}"""
    samples, failures, limited, timing, setup = [], 0, 0, {}, None
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "scenario":
            setup = scenario(decode(f[1:], single))
        elif f[0] == "sample":
            v = decode(f[1:], single)
            samples.append({"t": SAMPLE_TIME * len(samples), "x": v[:NX], "u": v[NX:NX + NU],
                            "phi_peak": v[NX + NU], "active": int(v[NX + NU + 1])})
        elif f[0] == "rti_status":
            failures += 1
        elif f[0] == "qp_limit":
            limited += 1
        elif f[0] == "timing" and f[1] != "runs":
            timing[f[1]] = {"mean_us": float(f[3]), "max_us": float(f[5])}
    return {"scenario": setup, "samples": samples, "failures": failures, "limited": limited,
            "ok": "ok" in text.split(), "timing": timing}


def metrics(run):
    """Closed-loop cost (sum over the samples of |x - xref|^2_Q + |u|^2_R with
    the OCP's weights, twice its stage cost), the largest violation of a bound
    by the plant, the load's final distance from the reference."""
    setup = run["scenario"]
    limits = setup["limits"]
    cost, violation = 0.0, 0.0
    for k, s in enumerate(run["samples"]):
        ref = setup["start"] if k < setup["change"] else setup["target"]
        cost += sum(w * (x - r) ** 2 for w, x, r in zip(setup["Q"], s["x"], ref))
        cost += sum(w * u ** 2 for w, u in zip(setup["R"], s["u"]))
        violation = max(violation, max(abs(u) for u in s["u"]) - limits["du"], abs(s["x"][UT]) - limits["uT"],
                        s["phi_peak"] - limits["phi"])
    last = run["samples"][-1]["x"]
    load = (last[XT] + last[XL] * math.sin(last[PHI]), last[XL] * math.cos(last[PHI]))
    target = setup["target"]
    distance = math.hypot(load[0] - target[XT], load[1] - target[XL])
    active = sum(1 for s in run["samples"] if s["active"] > 0)
    return {"cost": cost, "violation": violation, "final_distance": distance, "active_samples": active}


def largest_difference(run, other):
    """The largest difference of a plant state from the other run's, relative
    to the larger of 1 and that state's largest magnitude in the other run."""
    if len(run["samples"]) != len(other["samples"]):
        return math.inf
    largest = 0.0
    for i in range(NX):
        scale = max(1.0, max(abs(t["x"][i]) for t in other["samples"]))
        largest = max(largest, max(abs(s["x"][i] - t["x"][i]) for s, t in zip(run["samples"], other["samples"])) / scale)
    return largest


PHASES = ("integration", "condensing", "qp", "rest")


def board_settings(boards_dir, board):
    """(QEMU machine, core) of a board from its board.cmake."""
    text = open(os.path.join(boards_dir, board, "board.cmake")).read()
    return tuple(text.split("set({} ".format(key))[1].split(")")[0].split()[0]
                 for key in ("IRKGEN_BOARD_QEMU_MACHINE", "IRKGEN_BOARD_CORE"))


def run_qemu(args):
    """Runs the firmware with the plugin (qemu/run.py); returns (exit status,
    output, per-phase lists of (instructions, estimated cycles))."""
    code, output, regions = qemu_run.run_qemu(args, args.output_elf, qemu_run.symbols(args.output_elf))
    phases = {name: [] for name in PHASES}
    if 0 in regions:
        for r in range(1, len(regions)):
            instructions, histogram = qemu_run.net_region(regions, r)
            phases[PHASES[(r - 1) % len(PHASES)]].append((instructions, cycles.estimate(histogram, args.core)))
    return code, output, phases


def sample_cycles(phases):
    """Each sample's estimated cycles, its four phases together."""
    return [sum(phases[name][k][1] for name in PHASES) for k in range(len(phases[PHASES[0]]))]


def phase_figures(phases):
    """{phase: {mean_instructions, mean_cycles, max_cycles}} and the whole iteration's."""
    figures = {}
    for name, values in phases.items():
        figures[name] = {"mean_instructions": sum(v[0] for v in values) / len(values),
                         "mean_cycles": sum(v[1] for v in values) / len(values),
                         "max_cycles": max(v[1] for v in values)}
    totals = sample_cycles(phases)
    instructions = [sum(phases[name][k][0] for name in PHASES) for k in range(len(phases[PHASES[0]]))]
    figures["rti"] = {"mean_instructions": sum(instructions) / len(instructions),
                      "mean_cycles": sum(totals) / len(totals), "max_cycles": max(totals)}
    return figures


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("command", choices=("summary", "check", "qemu"))
    p.add_argument("output", help="the closed loop's output (for qemu: the ELF)")
    p.add_argument("--board")
    p.add_argument("--boards-dir")
    p.add_argument("--plugin")
    p.add_argument("--output", dest="output_file")
    p.add_argument("--phases", help="qemu: write the per-phase figures to this JSON file")
    p.add_argument("--timeout", type=float, default=300)
    p.add_argument("--deadline", type=float, help="qemu: the most estimated cycles one sample's RTI may take")
    p.add_argument("--single", action="store_true")
    p.add_argument("--tolerance", type=float, default=1e-6, help="constraint violation allowed")
    p.add_argument("--save")
    p.add_argument("--against")
    p.add_argument("--bound", type=float, default=1e-9)
    args = p.parse_args()
    if args.command == "qemu":
        args.output_elf = args.output
        args.machine, args.core = board_settings(args.boards_dir, args.board)
        code, output, phases = run_qemu(args)
        with open(args.output_file, "w") as f:
            f.write(output)
        if code != 0 or not phases["integration"]:
            sys.exit("FAIL: the firmware exited with {}\n{}".format(code, output[-2000:]))
        figures = phase_figures(phases)
        for name in PHASES + ("rti",):
            print("{:12s} instructions {:9.0f}  cycles mean {:9.0f} max {:9.0f}".format(
                name, figures[name]["mean_instructions"], figures[name]["mean_cycles"], figures[name]["max_cycles"]))
        if args.phases:
            with open(args.phases, "w") as f:
                json.dump(figures, f)
        if args.deadline is not None:
            totals = sample_cycles(phases)
            late = [k for k, cycles_k in enumerate(totals) if cycles_k > args.deadline]
            print("largest sample {:.0f} estimated cycles (sample {}), deadline {:.0f}".format(
                max(totals), totals.index(max(totals)), args.deadline))
            if late:
                sys.exit("FAIL: {} samples over the deadline, the first {}".format(len(late), late[0]))
        return
    run = parse(open(args.output).read(), args.single)
    if not run["samples"] or not run["scenario"]:
        sys.exit("FAIL: no scenario or no samples in the output")
    m = metrics(run)
    print("samples {} failures {} cost {:.6g} largest violation {:.3g} final load distance {:.3g} "
          "samples with active constraints {} QPs at their iteration limit {}".format(
              len(run["samples"]), run["failures"], m["cost"], m["violation"], m["final_distance"],
              m["active_samples"], run["limited"]))
    if args.command == "summary":
        for s in run["samples"]:
            print("{:5.1f} xT {:8.5f} xL {:8.5f} phi {:9.5f} uT {:8.4f} du {:9.4f} {:9.4f} active {}".format(
                s["t"], s["x"][XT], s["x"][XL], s["x"][PHI], s["x"][UT], s["u"][0], s["u"][1], s["active"]))
        return
    if args.save:
        with open(args.save, "w") as f:
            json.dump(run, f)
    problems = []
    if run["failures"] or not run["ok"]:
        problems.append("{} real-time iterations failed".format(run["failures"]))
    if m["violation"] > args.tolerance:
        problems.append("a constraint is violated by {:.3g} (tolerance {:.3g})".format(m["violation"], args.tolerance))
    if m["final_distance"] > 1e-2:
        problems.append("the load ends {:.3g} from its reference".format(m["final_distance"]))
    if m["active_samples"] == 0:
        problems.append("no constraint became active: the scenario does not test them")
    if args.against:
        other = json.load(open(args.against))
        difference = largest_difference(run, other)
        print("largest relative state difference from {}: {:.3g} (bound {:.3g})".format(os.path.basename(args.against),
                                                                              difference, args.bound))
        if difference > args.bound:
            problems.append("the trajectory differs from {} by {:.3g}".format(args.against, difference))
    if problems:
        sys.exit("FAIL: " + "; ".join(problems))
    print("closed loop ok")


if __name__ == "__main__":
    main()
