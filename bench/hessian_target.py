#!/usr/bin/env python3
"""The crane's gl4 integrator on the Cortex-M4F (QEMU mps2-an386, single
precision, 4 steps over 0.1 s) with IFT-R, --sens adjoint and --hessian: the
call's instructions, the integrator's text (flash), the firmware's .bss (RAM:
the memory struct and the harness's arrays, the same in each) and the call's
stack high-water mark, from the firmware the QEMU tests build
(tests/qemu/CMakeLists.txt). Build it first: cmake --build build.

usage: bench/hessian_target.py [--build build]"""
import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "qemu"))
import run  # noqa: E402  (qemu/run.py)

BOARD = "mps2-an386"
MODES = (("ift-r", "crane_gl4_n4_single"), ("adjoint", "crane_gl4_n4_adjoint_single"),
         ("hessian", "crane_gl4_n4_hessian_single"))


def sizes(target_dir, name):
    """(text of the integrator's object, bss of the firmware) from the .size file."""
    rows = [line.split() for line in open(os.path.join(target_dir, name + ".size")).read().splitlines()[1:]]
    elf = next(r for r in rows if r[5].endswith(".elf"))
    integrator = next(r for r in rows if "_integrator.c" in r[5])
    return int(integrator[0]), int(elf[2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = ap.parse_args()
    qemu_dir = os.path.join(args.build, "tests", "qemu")
    target_dir = os.path.join(qemu_dir, BOARD, "target")
    print("| mode | instructions | / ift-r | text B | bss B | stack B |")
    print("| --- | --- | --- | --- | --- | --- |")
    base = None
    for mode, name in MODES:
        output, instructions, _, _ = run.measure_built(qemu_dir, BOARD, name)
        result = run.parse(output, double=False)
        if result.get("status") != 0:
            sys.exit("{}: status {}".format(name, result.get("status")))
        base = base or instructions
        text, bss = sizes(target_dir, name)
        print("| {} | {:,} | {:.2f}x | {:,} | {:,} | {:,} |".format(mode, instructions, instructions / base, text, bss,
                                                                 result["stack_bytes"]))


if __name__ == "__main__":
    sys.exit(main())
