#!/usr/bin/env python3
"""Run-time cost of --max-function-lines on the Cortex-M4F: one integrator
(the 4-mass chain, gl4, 4 steps, single precision by default) generated
unsplit and at each bound, cross-compiled at -O2 with a firmware that calls
it once between the instruction-count markers, and run under QEMU
(mps2-an386) with the project's plugin. Prints the instructions per call,
their ratio to the unsplit code, and whether the results are the same bits.
With --baseline, the code of another irkgen (e.g. built from an earlier
commit) at its default bound is one more row.

  python3 bench/split_cost.py --build build [--lines 600,300] [--model models/chain.irk]
      [--x0 0.3333333,0.6666667,0,...] [--u 0.1,-0.1,0.2] [--method gl4] [--steps 4]
      [--baseline OTHER/irkgen]

Needs the native build's insn_count plugin (built with the QEMU tests).
"""
import argparse
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "qemu"))
import run as qemu_run  # noqa: E402

CPU = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]
MAIN = """#include "counter.h"
#include "semihost.h"
#include "m_integrator.h"
static m_memory mem;
static m_real x[M_NX], dx[M_NX * M_NW];
static const m_real x0[M_NX] = {%s};
static const m_real u[M_NU] = {%s};
int main(void)
{
    int status;
    irkgen_marker_begin();
    irkgen_marker_end();
    irkgen_marker_begin();
    status = m_integrate(&mem, 0, x0, u, 0, x, dx);
    irkgen_marker_end();
    semihost_write_count("status", (unsigned long)status);
    semihost_write_words("x", x, (int)sizeof x);
    semihost_write_words("dx", dx, (int)sizeof dx);
    return status;
}
"""
# The chain's rest position for N = 4 (tests/support/model_scenarios.h); u moves the end.
CHAIN_X0 = "0.3333333f, 0.6666667f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0"
CHAIN_U = "0.1f, -0.1f, 0.2f"


def firmware(irkgen, args, bound, name, work, options=()):
    """The firmware ELF of one integrator; `options` are more irkgen flags."""
    out = os.path.join(work, name)
    subprocess.run([irkgen, args.model, "-o", out, "--prefix", "m_", "--method", args.method, "--steps",
                    str(args.steps), "--precision", "single"] +
                   (["--max-function-lines", str(bound)] if bound else []) + list(options), check=True)
    main = os.path.join(out, "main.c")
    with open(main, "w") as f:
        f.write(MAIN % (args.x0, args.u))
    return link_firmware(out, [main, os.path.join(out, "m_integrator.c")], out + ".elf")


def link_firmware(include, sources, elf):
    """An mps2-an386 ELF (Cortex-M4F, -O2) of `sources` (C files or objects) with target/'s
    startup, semihosting and counter, the generated header in `include`."""
    target = os.path.join(ROOT, "target")
    subprocess.run(["arm-none-eabi-gcc"] + CPU + ["-O2", "-std=c89", "-ffunction-sections", "-fdata-sections",
                    "-I" + target, "-I" + include] + sources +
                   [os.path.join(target, f) for f in ("startup.c", "semihost.c", "counter.c")] +
                   ["-T", os.path.join(ROOT, "boards", "mps2.ld"), "-L", os.path.join(ROOT, "boards"),
                    "--specs=nosys.specs", "-nostartfiles", "-Wl,--gc-sections", "-lm", "-o", elf], check=True)
    return elf


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--model", default=os.path.join(ROOT, "models", "chain.irk"))
    p.add_argument("--lines", default="600,300")
    p.add_argument("--x0", default=CHAIN_X0, help="initializer of x0 (C, single precision)")
    p.add_argument("--u", default=CHAIN_U, help="initializer of u")
    p.add_argument("--method", default="gl4")
    p.add_argument("--steps", type=int, default=4)
    p.add_argument("--baseline", help="another irkgen whose code (default bound) is compared too")
    args = p.parse_args()
    irkgen = os.path.join(args.build, "generator", "irkgen")
    plugin = os.path.join(args.build, "tests", "qemu", "insn_count.so")
    bounds = [10000000] + [int(v) for v in args.lines.split(",")]
    print("{} {}, {} steps, single, Cortex-M4F (QEMU mps2-an386): instructions per call".format(
        os.path.basename(args.model), args.method, args.steps))
    print("{:>10} {:>14} {:>10} {:>14}".format("lines", "instructions", "vs whole", "results"))
    runs = [(irkgen, bound, "whole" if bound == bounds[0] else str(bound)) for bound in bounds]
    if args.baseline:
        runs.append((args.baseline, None, "baseline"))
    with tempfile.TemporaryDirectory() as work:
        reference = None
        for generator, bound, label in runs:
            elf = firmware(generator, args, bound, label, work)
            ns = argparse.Namespace(machine="mps2-an386", plugin=plugin, elf=elf, timeout=120)
            output, instructions, _ = qemu_run.measure(ns)
            results = [l for l in output.splitlines() if l.split()[:1] in (["x"], ["dx"])]
            if reference is None:
                reference = (instructions, results)
            print("{:>10} {:>14} {:>10.3f} {:>14}".format(
                label, instructions, instructions / reference[0],
                "same bits" if results == reference[1] else "DIFFER"), flush=True)


if __name__ == "__main__":
    main()
