#!/usr/bin/env python3
"""Finds, per method and state accuracy, the fewest steps whose integrator reaches it. Each
candidate is generated with the options given after --, compiled with its driver and run on
the model's scenario; the error is the maximum relative error over the states at T (exactly
zero states skipped) against a gl8 run with 400 steps and 8 Newton iterations. The counts
double until one reaches the accuracy, then bisect between it and the one before.

  bench/find_step_counts.py --irkgen build/generator/irkgen --model models/kite_dae.irk \\
      --input "0 43.30127018922193 0 25 0 10 0 50 0 0 0.8 0 0.4 0 0 0.8" \\
      --methods gl4 radau5 --accuracies 1e-2 1e-3 -- --horizon 1

bench/generate_at_fewest_steps.py generates the benchmarks' integrators at the counts this
finds, during their build (bench/CMakeLists.txt).
"""
import argparse
import os
import shutil
import subprocess
import tempfile


def end_state(args, method, steps, extra):
    d = tempfile.mkdtemp(prefix="steps_", dir=args.work)
    try:
        subprocess.run([args.irkgen, args.model, "-o", d, "--prefix", "s_", "--emit-driver", "--method", method,
                        "--steps", str(steps), *args.options, *extra], check=True)
        subprocess.run("cc -O0 {0}/*.c -lm -o {0}/driver".format(d), shell=True, check=True)
        out = subprocess.run(os.path.join(d, "driver"), input=args.input, capture_output=True, text=True).stdout
    finally:
        shutil.rmtree(d)
    for line in out.splitlines():
        if line.startswith("x "):
            return [float(v) for v in line.split()[1:]]
    return None  # a nonzero status


def error_function(args, method):
    """n -> the max relative state error at T of `method` in n steps (cached)."""
    ref = end_state(args, "gl8", 400, ["--newton", "8", "--sens", "none"])
    cache = {}

    def error(n):
        if n not in cache:
            x = end_state(args, method, n, [])
            cache[n] = float("inf") if x is None else max(abs(a - b) / abs(b) for a, b in zip(x, ref) if b != 0)
        return cache[n]
    return error


def fewest_steps(error, accuracy, max_steps):
    """The first count of a run reaching `accuracy` whose predecessor does not, or None."""
    n = 1
    while error(n) > accuracy:
        if n >= max_steps:
            return None
        n = min(2 * n, max_steps)
    low, high = n // 2, n  # error(low) > accuracy, or low = 0
    while high - low > 1:
        mid = (low + high) // 2
        if error(mid) <= accuracy:
            high = mid
        else:
            low = mid
    return high


def parser(description):
    p = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--irkgen", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--input", required=True, help="the driver's stdin: t0, x0, [z0,] u, p")
    p.add_argument("--max-steps", type=int, default=4096)
    p.add_argument("--work", default=tempfile.gettempdir())
    p.add_argument("options", nargs="*", help="irkgen options after --, e.g. --horizon 1")
    return p


def main():
    p = parser(__doc__)
    p.add_argument("--methods", nargs="+", required=True)
    p.add_argument("--accuracies", nargs="+", type=float, required=True)
    args = p.parse_args()
    for method in args.methods:
        error = error_function(args, method)
        for accuracy in args.accuracies:
            n = fewest_steps(error, accuracy, args.max_steps)
            if n is None:
                print(method, accuracy, "not within", args.max_steps, "steps:", error(args.max_steps), flush=True)
            else:
                print(method, accuracy, n, error(n), flush=True)


if __name__ == "__main__":
    main()
