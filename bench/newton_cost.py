#!/usr/bin/env python3
"""Instruction cost on the Cortex-M4F (QEMU mps2-an386, single precision, -O2) of the
Newton convergence test, the bounded recovery, a second first-step iteration and the error
estimate (issue 16): the crane,
gl4, one step over 0.1 s (the QEMU baseline's integrator), per row one set of irkgen options,
counted between the firmware's markers with the project's insn_count plugin. With --baseline,
the code of another irkgen (e.g. built from the commit before the convergence test) is the
first row. The ratios are to the first row; "results" compares x and dx bit for bit.

  python3 bench/newton_cost.py --build build [--baseline OLD/irkgen] [--steps 1]
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import split_cost  # noqa: E402

ROOT = split_cost.ROOT
CRANE_X0 = "0.5f, 0.1f, 0.7f, -0.1f, 0.5f, -0.07f, 0.2f, -0.3f"
ROWS = [("default", []), ("--newton-recover 0", ["--newton-recover", "0"]),
        ("--newton-init 2", ["--newton-init", "2"]),
        ("--error-estimate", ["--error-estimate", "--rtol", "1"])]  # loose: the firmware's exit status is 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--baseline")
    p.add_argument("--steps", type=int, default=1)
    p.add_argument("--method", default="gl4")
    args = p.parse_args()
    args.model, args.x0, args.u = os.path.join(ROOT, "models", "crane.irk"), CRANE_X0, "0, 0"
    irkgen = os.path.join(args.build, "generator", "irkgen")
    plugin = os.path.join(args.build, "tests", "qemu", "insn_count.so")
    runs = ([(args.baseline, "baseline", [])] if args.baseline else []) + [(irkgen, l, o) for l, o in ROWS]
    print("crane {}, {} step(s) over 0.1 s, single, Cortex-M4F: instructions per call".format(args.method, args.steps))
    print("{:>20} {:>14} {:>8} {:>11}".format("options", "instructions", "ratio", "results"))
    with tempfile.TemporaryDirectory() as work:
        first = None
        for i, (generator, label, options) in enumerate(runs):
            elf = split_cost.firmware(generator, args, None, "run%d" % i, work, options)
            ns = argparse.Namespace(machine="mps2-an386", plugin=plugin, elf=elf, timeout=120)
            output, instructions, _ = split_cost.qemu_run.measure(ns)
            results = [l for l in output.splitlines() if l.split()[:1] in (["x"], ["dx"])]
            first = first or (instructions, results)
            print("{:>20} {:>14} {:>8.4f} {:>11}".format(label, instructions, instructions / first[0],
                                                       "same bits" if results == first[1] else "differ"),
                  flush=True)


if __name__ == "__main__":
    main()
