#!/usr/bin/env python3
"""Checks that a change to the generator leaves its output byte-identical.

  scripts/same_output.py [--base REV] [--build DIR] [--jobs N] [--keep DIR]

Builds irkgen at REV (default HEAD) in a temporary git worktree and the
working tree's irkgen in DIR (default build/), then runs both on the matrix
below and compares every file they write, their standard output and error,
and their exit status. Prints one line per configuration that differs and a
summary; exits 1 when any differs. For refactorings that must not change the
generated code (and for finding out what a change that should does touch).

The matrix: every model of models/ and tests/models/ (and the chain of masses
at N = 6) x every method x the option sets the tests and benchmarks use:
each sensitivity scheme, --structure none, QR, continuous output of every
output group, --error-estimate, single precision, the driver with --profile,
other initial guesses, recovery and iteration counts, small function splits,
--worst-path and --report. A configuration the generator refuses is compared too: both
must refuse it with the same message.
"""
import argparse
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ["erk1", "erk2", "erk3", "erk4", "gl2", "gl4", "gl6", "gl8", "radau1", "radau3", "radau5", "sdirk2", "esdirk3",
           "esdirk4"]
OPTION_SETS = [
    [],
    ["--sens", "ift"],
    ["--sens", "ind-ad"],
    ["--sens", "fd"],
    ["--sens", "none"],
    ["--structure", "none"],
    ["--linear-solver", "qr"],
    ["--error-estimate", "--steps", "3"],
    ["--precision", "single"],
    ["--precision", "single", "--sens", "none", "--steps", "4"],
    ["--emit-driver", "--profile"],
    ["--init", "warm", "--first-guess", "rhs", "--newton", "3", "--newton-init", "0"],
    ["--steps", "5", "--horizon", "0.5", "--newton-recover", "0", "--newton-tol", "1e-8", "--alg-newton", "2"],
    ["--max-function-lines", "150", "--steps", "2"],
    ["--worst-path", "--steps", "3"],
    ["--report"],
]


def models():
    found = []
    for folder in ("models", os.path.join("tests", "models")):
        for name in sorted(os.listdir(os.path.join(ROOT, folder))):
            if name.endswith(".irk"):
                found.append(([os.path.join(folder, name)], name[:-4]))
    found.append(([os.path.join("models", "chain.irk"), "--const", "N=6"], "chain6"))
    return found


def output_sets(model_path):
    """An --output set per output group of the model, and one with all of them."""
    with open(os.path.join(ROOT, model_path)) as f:
        groups = re.findall(r"^\s*output\s+(\w+)\s*=", f.read(), re.M)
    sets = [["--output", g + ":7"] for g in groups]
    if groups:
        every = []
        for i, g in enumerate(groups):
            every += ["--output", g + (":0.013,0.05,0.1" if i % 2 == 0 else ":3")]
        sets.append(every + ["--steps", "3", "--emit-driver"])
    return sets


def configurations():
    for model_args, stem in models():
        for method in METHODS:
            for options in OPTION_SETS + output_sets(model_args[0]):
                yield model_args + ["--method", method] + options, stem


def build(source, build_dir):
    if not os.path.exists(os.path.join(build_dir, "build.ninja")):
        subprocess.run(["cmake", "-S", source, "-B", build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release"],
                       check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build_dir, "--target", "irkgen"], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(build_dir, "generator", "irkgen")


def run(irkgen, args, out_dir):
    """(exit status, stdout, stderr, {file name: bytes}) of one generation."""
    os.makedirs(out_dir)
    command = [irkgen] + args + ([] if "--report" in args else ["-o", out_dir])
    p = subprocess.run(command, cwd=ROOT, capture_output=True, timeout=600)
    files = {}
    for name in sorted(os.listdir(out_dir)):
        with open(os.path.join(out_dir, name), "rb") as f:
            files[name] = f.read()
    shutil.rmtree(out_dir)
    return p.returncode, p.stdout, p.stderr, files


def compare(old, new, args, work, index):
    a = run(old, args, os.path.join(work, "old%d" % index))
    b = run(new, args, os.path.join(work, "new%d" % index))
    problems = []
    for what, x, y in (("exit status", a[0], b[0]), ("stdout", a[1], b[1]), ("stderr", a[2], b[2])):
        if x != y:
            problems.append(what)
    if sorted(a[3]) != sorted(b[3]):
        problems.append("files %s against %s" % (sorted(a[3]), sorted(b[3])))
    else:
        problems += [name for name in a[3] if a[3][name] != b[3][name]]
    return problems, a[0] == 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--base", default="HEAD", help="the revision to compare against (default HEAD)")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"), help="the working tree's build (default build/)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--keep", help="build the base here and keep it (default: a temporary folder)")
    args = parser.parse_args()

    # The revision as this checkout names it (in a kept worktree, HEAD is the worktree's own).
    base = subprocess.run(["git", "-C", ROOT, "rev-parse", "--verify", args.base + "^{commit}"], check=True,
                          capture_output=True, text=True).stdout.strip()
    base_dir = args.keep or tempfile.mkdtemp(prefix="irkgen-base-")
    tree = os.path.join(base_dir, "tree")
    if not os.path.exists(tree):
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", tree, base], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    else:
        subprocess.run(["git", "-C", tree, "checkout", "-q", "--detach", base], check=True)
    try:
        old = build(tree, os.path.join(base_dir, "build"))
        new = build(ROOT, args.build)
        configs = list(configurations())
        work = tempfile.mkdtemp(prefix="irkgen-same-")
        differ = refused = 0
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            futures = [pool.submit(compare, old, new, c, work, i) for i, (c, _) in enumerate(configs)]
            for (config, _), future in zip(configs, futures):
                problems, ok = future.result()
                if not problems and not ok:
                    refused += 1
                if problems:
                    differ += 1
                    print("differs: irkgen %s: %s" % (" ".join(config), ", ".join(problems)))
        shutil.rmtree(work)
        print("%d configurations against %s: %d identical (%d of them refused by both with the same message), "
              "%d differ" % (len(configs), args.base, len(configs) - differ, refused, differ))
        return 1 if differ else 0
    finally:
        if not args.keep:
            subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", tree], check=False)
            shutil.rmtree(base_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
