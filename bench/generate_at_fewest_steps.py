#!/usr/bin/env python3
"""Generates a benchmark's integrator at the fewest steps that reach a state accuracy
(bench/find_step_counts.py), so that every method is timed at its own count: the count is
found during the build and lands in the header as <PREFIX>STEPS.

  bench/generate_at_fewest_steps.py --irkgen IRKGEN --model M.irk --input "t0 x0 ..." \\
      --method gl4 --accuracy 1e-6 --out DIR --prefix P_ -- --horizon 1 [irkgen options]
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import find_step_counts  # noqa: E402


def main():
    p = find_step_counts.parser(__doc__)
    p.add_argument("--method", required=True)
    p.add_argument("--accuracy", type=float, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--prefix", required=True)
    args = p.parse_args()
    # The search runs without the options that only add outputs (continuous output):
    # the states at T are the same.
    search = [o for i, o in enumerate(args.options)
              if o != "--output" and (i == 0 or args.options[i - 1] != "--output")]
    options, args.options = args.options, search
    n = find_step_counts.fewest_steps(find_step_counts.error_function(args, args.method), args.accuracy,
                                      args.max_steps)
    if n is None:
        n = args.max_steps
        print("%s: %s does not reach %g within %d steps; generated at %d" % (
            args.model, args.method, args.accuracy, n, n), file=sys.stderr)
    os.makedirs(args.out, exist_ok=True)
    subprocess.run([args.irkgen, args.model, "-o", args.out, "--prefix", args.prefix, "--method", args.method,
                    "--steps", str(n), *options], check=True)


if __name__ == "__main__":
    main()
