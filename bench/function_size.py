#!/usr/bin/env python3
"""Compile time and peak memory against the size of the generated functions
(--max-function-lines), for choosing its default: one model and method
generated with each bound, compiled at -O2 by gcc, clang and
arm-none-eabi-gcc (Cortex-M4F flags), with the source size, the longest
function and the Cortex-M4F text. Runs the compiles one at a time so that
their times compare.

  python3 bench/function_size.py --build build [--model models/chain.irk]
      [--const N=4] [--method gl4] [--precision single] [--lines 150,300,600,1200,0]
      [--compilers gcc,clang,arm-none-eabi-gcc]

A bound of 0 means no splitting (every function whole).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FLAGS = {
    "gcc": ["-std=c89", "-O2"],
    "clang": ["-std=c89", "-O2"],
    "arm-none-eabi-gcc": ["-std=c89", "-O2", "-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"],
}


def longest_function(source):
    """Lines of the longest function body: from a line '{' at column 0 to '}'."""
    longest, start = 0, None
    for number, line in enumerate(open(source)):
        if line.startswith("{"):
            start = number
        elif line.startswith("}") and start is not None:
            longest = max(longest, number - start)
            start = None
    return longest


def compile_measured(cc, source, obj):
    """Seconds and peak kilobytes (the compiler's largest process) of one compile."""
    start = time.monotonic()
    proc = subprocess.Popen([cc] + FLAGS[cc] + ["-c", source, "-o", obj], stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.monotonic() - start
    if status != 0:
        sys.exit("FAIL: {} {}:\n{}".format(cc, source, proc.stderr.read().decode()[-2000:]))
    return seconds, usage.ru_maxrss


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--model", default=os.path.join(ROOT, "models", "chain.irk"))
    p.add_argument("--const", action="append", default=[])
    p.add_argument("--method", default="gl4")
    p.add_argument("--precision", default="single")
    p.add_argument("--lines", default="150,300,600,1200,0")
    p.add_argument("--compilers", default="gcc,clang,arm-none-eabi-gcc")
    args = p.parse_args()
    irkgen = os.path.join(args.build, "generator", "irkgen")
    compilers = args.compilers.split(",")
    print("{} {} {} {}: -O2 compile time [s] and peak memory [MB] per --max-function-lines".format(
        os.path.basename(args.model), " ".join("--const " + c for c in args.const), args.method, args.precision))
    print("{:>8} {:>10} {:>10}".format("lines", "source KB", "longest") +
          "".join(" {:>24}".format(cc) for cc in compilers))
    with tempfile.TemporaryDirectory() as work:
        for bound in [int(v) for v in args.lines.split(",")]:
            out = os.path.join(work, "b{}".format(bound))
            cmd = [irkgen, args.model, "-o", out, "--prefix", "m_", "--method", args.method, "--precision",
                   args.precision, "--max-code-kb", "100000", "--max-unknowns", "1000",
                   "--max-function-lines", str(bound if bound > 0 else 10000000)]
            for c in args.const:
                cmd += ["--const", c]
            subprocess.run(cmd, check=True)
            source = os.path.join(out, "m_integrator.c")
            row = "{:>8} {:>10.0f} {:>10}".format(bound if bound > 0 else "whole", os.path.getsize(source) / 1024.0,
                                                   longest_function(source))
            for cc in compilers:
                obj = os.path.join(out, cc + ".o")
                seconds, kilobytes = compile_measured(cc, source, obj)
                row += " {:>14.1f} s {:>6.0f} MB".format(seconds, kilobytes / 1024.0)
                if cc == "arm-none-eabi-gcc":
                    size = subprocess.run(["arm-none-eabi-size", obj], check=True, capture_output=True, text=True)
                    row += " text {:.0f} KB".format(int(size.stdout.splitlines()[-1].split()[0]) / 1024.0)
            print(row, flush=True)


if __name__ == "__main__":
    main()
