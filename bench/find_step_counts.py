#!/usr/bin/env python3
"""Finds, per method and state accuracy, the fewest steps whose integrator reaches it: the
step counts of the benchmarks' tables (bench/CMakeLists.txt). Each candidate is generated with
the options given after --, compiled with its driver and run on the model's scenario; the
error is the maximum relative error over the states at T (exactly zero states skipped) against
a gl8 run with 400 steps and 8 Newton iterations.

  bench/find_step_counts.py --irkgen build/generator/irkgen --model models/kite_dae.irk \\
      --input "0 43.30127018922193 0 25 0 10 0 50 0 0 0.8 0 0.4 0 0 0.8" \\
      --methods gl4 radau5 --accuracies 1e-2 1e-3 -- --horizon 1
"""
import argparse
import os
import subprocess
import tempfile


def end_state(args, method, steps, extra):
    d = tempfile.mkdtemp(prefix="steps_", dir=args.work)
    subprocess.run([args.irkgen, args.model, "-o", d, "--prefix", "s_", "--emit-driver", "--method", method,
                    "--steps", str(steps), *args.options, *extra], check=True)
    subprocess.run("cc -O0 {0}/*.c -lm -o {0}/driver".format(d), shell=True, check=True)
    out = subprocess.run(os.path.join(d, "driver"), input=args.input, capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("x "):
            return [float(v) for v in line.split()[1:]]
    return None  # a nonzero status


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--irkgen", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--input", required=True, help="the driver's stdin: t0, x0, [z0,] u, p")
    p.add_argument("--methods", nargs="+", required=True)
    p.add_argument("--accuracies", nargs="+", type=float, required=True)
    p.add_argument("--max-steps", type=int, default=1000)
    p.add_argument("--work", default=tempfile.gettempdir())
    p.add_argument("options", nargs="*", help="irkgen options after --, e.g. --horizon 1")
    args = p.parse_args()
    ref = end_state(args, "gl8", 400, ["--newton", "8", "--sens", "none"])
    cache = {}

    def error(method, n):
        if (method, n) not in cache:
            x = end_state(args, method, n, [])
            cache[(method, n)] = float("inf") if x is None else max(
                abs(a - b) / abs(b) for a, b in zip(x, ref) if b != 0)
        return cache[(method, n)]

    for method in args.methods:
        for accuracy in args.accuracies:
            n = 1  # grow geometrically, then step back while the accuracy still holds
            while n <= args.max_steps and error(method, n) > accuracy:
                n = max(n + 1, int(n * 1.25))
            if n > args.max_steps:
                print(method, accuracy, "not within", args.max_steps, "steps:", error(method, args.max_steps), flush=True)
                continue
            while n > 1 and error(method, n - 1) <= accuracy:
                n -= 1
            print(method, accuracy, n, error(method, n), flush=True)


if __name__ == "__main__":
    main()
