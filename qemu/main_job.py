#!/usr/bin/env python3
"""The README's main job on the target: the crane integrator generated with
the default options in single precision, run on the default board under QEMU
(via qemu/run.py), compared with the native double-precision build of the same
options, with instruction counts, the cycle estimate, flash, RAM and stack."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycles  # noqa: E402
import firmware_info  # noqa: E402
import run  # noqa: E402

STATES = ["xT", "vT", "xL", "vL", "phi", "omega", "uT", "uL"]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True, help="the native build folder")
    p.add_argument("--board", default="mps2-an386")
    a = p.parse_args()
    qemu_dir = os.path.join(a.build, "tests", "qemu")
    cross = os.path.join(qemu_dir, a.board)
    name = "crane_main_single"
    elf = os.path.join(cross, "target", name + ".elf")
    output, instructions, histogram, info = run.measure_built(qemu_dir, a.board, name)
    result = run.parse(output, double=False)
    steps = firmware_info.header_macro(os.path.join(cross, "target", name, name + "_integrator.h"),
                                       name.upper() + "_STEPS")
    native = firmware_info.vector(os.path.join(qemu_dir, "vectors", "crane_main_double_vectors.h"))
    x, dx = result["x"], result["dx"]
    nw = len(dx) // len(x)
    est = cycles.estimate(histogram, info["core"])

    print("irkgen main job: models/crane.irk with the default options (gl4, {} step(s) over 0.1 s, IFT-R"
          " sensitivities) in single precision on {} ({}) under QEMU".format(steps, a.board, info["core"]))
    print("status {}".format(result["status"]))
    print("x(T):")
    for n, v in zip(STATES, x):
        print("  {:<6} {: .8e}".format(n, v))
    print("d omega(T) / d (x0, u):")
    print("  " + " ".join("{: .5e}".format(v) for v in dx[5 * nw:6 * nw]))
    ex = max(abs(v - r) / abs(r) for v, r in zip(x, native["test_expected_x"]))
    scale = max(abs(v) for v in native["test_expected_dx"])
    edx = max(abs(v - r) for v, r in zip(dx, native["test_expected_dx"])) / scale
    print("error against the native double-precision build:")
    print("  states: max_i |x_i - x_i,double| / |x_i,double| = {:.3e}".format(ex))
    print("  sensitivities: max |dx - dx_double| / max |dx_double| = {:.3e}".format(edx))
    print("instructions: {} per call, {:.0f} per step (exact, QEMU plugin)".format(instructions, instructions / steps))
    print("estimated cycles: {} per call, {:.0f} per step ({} TRM timings; an estimate, see qemu/cycles.py)".format(
        est, est / steps, info["core"]))
    text, data, bss = firmware_info.integrator_sizes(cross, name)
    memory = firmware_info.symbol_size(elf, "memory")
    stack, external = firmware_info.worst_case_stack(cross, name, "crane_main_single_integrate")
    print("integrator: flash {} bytes (text), RAM {} bytes (data + bss) + {} bytes of caller-owned memory struct".format(
        text, data + bss, memory))
    print("stack: worst case {} bytes from the call graph (-fcallgraph-info; plus {}), {} bytes measured"
          " high-water mark of the whole firmware".format(stack, ", ".join(external) or "nothing else",
                                                         result["stack_bytes"]))
    return 0 if result["status"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
