#!/usr/bin/env python3
"""Native speed of one generated integrator under each optimisation flag set
of tests/contract/status_matrix.cmake: the crane, gl4, 4 steps over 0.1 s,
double, IFT-R sensitivities (the QEMU baseline's configuration), compiled by
gcc and clang with its driver. Two figures per build and their ratios to -O2:
  - instructions per call, exact: callgrind's count of `driver --bench`
    at two call counts, differenced (start-up cancels);
  - microseconds per call from `driver --bench`, in interleaved rounds (every
    flag set once per round, each round starting at another one), the median
    of the rounds' medians: on a noisy machine only differences well above
    the spread between rounds mean anything.

  python3 bench/flag_speed.py --build build [--rounds 5] [--calls 20000]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CRANE_INPUT = "0  0.5 0.1 0.7 -0.1 0.5 -0.07 0.2 -0.3  0.1 -0.2"


def flag_sets():
    text = open(os.path.join(ROOT, "tests", "contract", "status_matrix.cmake")).read()
    block = text[text.index("set(IRKGEN_FLAG_SETS"):]
    block = block[:block.index(")")]
    return [(tag, flags.split(",")) for tag, flags in re.findall(r'"([^"|]+)\|([^"]+)"', block)]


def instructions_per_call(exe):
    """Callgrind's instruction count per integrate call: the driver makes
    16 * (N / 15) calls for --bench N (a warm-up batch and 15 timed ones)."""
    counts = []
    for calls in (1500, 3000):
        err = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", exe, "--bench",
                              str(calls)], input=CRANE_INPUT, capture_output=True, text=True, check=True).stderr
        counts.append(int(re.search(r"Collected : (\d+)", err).group(1)))
    return (counts[1] - counts[0]) / (16 * (3000 // 15 - 1500 // 15))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--calls", type=int, default=20000)
    p.add_argument("--compilers", nargs="*", default=["gcc", "clang"])
    args = p.parse_args()
    irkgen = os.path.join(args.build, "generator", "irkgen")
    sets = flag_sets()
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([irkgen, os.path.join(ROOT, "models", "crane.irk"), "-o", work, "--method", "gl4", "--steps",
                        "4", "--emit-driver"], check=True)
        drivers = []
        for cc in args.compilers:
            for tag, flags in sets:
                exe = os.path.join(work, "{}-{}".format(cc, tag))
                subprocess.run([cc, "-std=c89"] + flags + [os.path.join(work, "crane_integrator.c"),
                                                           os.path.join(work, "crane_driver.c"), "-lm", "-o", exe],
                               check=True)
                drivers.append((cc, tag, flags, exe))
        times = {exe: [] for *_, exe in drivers}
        for round_ in range(args.rounds):
            # each round starts at another build, so that no flag set always runs first
            shift = round_ % len(drivers)
            for *_, exe in drivers[shift:] + drivers[:shift]:
                out = subprocess.run([exe, "--bench", str(args.calls)], input=CRANE_INPUT, capture_output=True,
                                     text=True, check=True).stdout
                if "status 0" not in out:
                    sys.exit("FAIL: {} returned {}".format(exe, out))
                times[exe].append(float(re.search(r"us_per_call (\S+)", out).group(1)))
        counts = {exe: instructions_per_call(exe) for *_, exe in drivers}
    print("crane gl4, 4 steps, double, IFT-R, x86-64: instructions per call (callgrind) and us per call "
          "(median of {} interleaved rounds of {} calls)".format(args.rounds, args.calls))
    print("{:<6} {:<18} {:>14} {:>8} {:>10} {:>8}".format("cc", "flags", "instructions", "vs -O2", "us/call",
                                                         "vs -O2"))
    for cc in args.compilers:
        rows = [(tag, counts[exe], statistics.median(times[exe])) for c, tag, _, exe in drivers if c == cc]
        ref_count, ref_time = rows[0][1], rows[0][2]
        for tag, count, t in rows:
            print("{:<6} {:<18} {:>14.0f} {:>8.2f} {:>10.3f} {:>8.2f}".format(cc, tag, count, count / ref_count, t,
                                                                         t / ref_time))


if __name__ == "__main__":
    main()
