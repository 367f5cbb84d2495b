#!/usr/bin/env python3
"""Target benchmark: instructions and estimated cycles per gl4 crane step with
sensitivities, Cortex-M4F single precision and Cortex-M7 double precision,
next to the operation count of a dense LU step and the published peer figures.
Uses the test firmware of the native build (tests/qemu)."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycles  # noqa: E402
import run  # noqa: E402

# ACADO's exported gl4 crane integrator, counted exactly under QEMU at -O2
# (figures from the issue that asked for this benchmark).
PEERS = {"mps2-an386": 53580, "mps2-an500": 33261}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True)
    a = p.parse_args()
    qemu_dir = os.path.join(a.build, "tests", "qemu")
    steps, m, nw, newton = 4, 16, 10, 2
    lu = sum((m - k - 1) * (m - k) for k in range(m))
    solves = (newton + nw) * m * m
    print("crane, gl4, {} steps over 0.1 s, IFT-R sensitivities (10 directions), -O2".format(steps))
    print("dense straight-line reference per step: LU of the {0}x{0} Newton matrix {1} multiply-adds + {2} solves "
          "{3} multiply-adds = {4}".format(m, lu, newton + nw, solves, lu + solves))
    print("{:<12} {:<9} {:>13} {:>13} {:>15} {:>16}".format("board", "precision", "instr/call", "instr/step",
                                                            "est.cycles/step", "ACADO instr/step"))
    for board, precision in [("mps2-an386", "single"), ("mps2-an500", "double"), ("mps2-an500", "single")]:
        _, instructions, histogram, info = run.measure_built(qemu_dir, board, "crane_gl4_n4_" + precision)
        est = cycles.estimate(histogram, info["core"])
        peer = PEERS.get(board) if (board, precision) != ("mps2-an500", "single") else None
        print("{:<12} {:<9} {:>13} {:>13.0f} {:>15.0f} {:>16}".format(board, precision, instructions,
                                                                      instructions / steps, est / steps,
                                                                      peer if peer else "-"))


if __name__ == "__main__":
    main()
