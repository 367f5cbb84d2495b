#!/usr/bin/env python3
"""Work-precision of the diagonally implicit methods (issue 37): per model, the fewest
steps at which each method, with IFT-R sensitivities and the default iterations, reaches
a state error of 1e-6 at T, found here at run time (bench/find_step_counts.py's doubling
and bisection; the error of a count is that of its generated integrator, compiled at
-O0), then the time
of one call of each at its count (-O2, the generated driver's --bench), in interleaved
rounds: per round, esdirk4's time over the faster of gl4 and radau5.

The error is bench/robustness.py's: max over the states of |x - ref| / (|ref| + 1e-3),
against the published HIRES solution or a radau5 run of many steps, 8 Newton
iterations (the others; gl4 for the dense model, whose radau5 block of 60 unknowns
exceeds the default --max-code-kb). A method the generator refuses is reported so.

With --plugin (the build's tests/qemu/insn_count.so) a second table: esdirk4 next to
gl4 on the Cortex-M4F (single precision, IFT-R, one call of 4 steps under QEMU
mps2-an386): text KB of the integrator at arm-none-eabi-gcc -O2 and instructions per
step (bench/structure_report.py's firmware).

  python3 bench/work_precision.py --irkgen build/generator/irkgen [--rounds 5]
      [--models chain6,dense,hires,pendulum] [--methods esdirk4,gl4,radau5] [--jobs 2]
      [--plugin build/tests/qemu/insn_count.so]

Prints markdown tables (docs/BENCHMARKS.md, "Diagonally implicit methods").
"""
import argparse
import concurrent.futures
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import robustness  # noqa: E402  (its problems, reference runs and error measure)
import find_step_counts  # noqa: E402  (the search for the fewest steps)
import structure_report  # noqa: E402  (its Cortex-M4F firmware and measurement)

ROOT = robustness.ROOT
ACCURACY = 1e-6
# N = 6: the free masses on the line to the end at (1, 0, 0), at rest; u moves the end.
CHAIN6_INPUT = "0 " + " ".join(["0.2", "0.4", "0.6", "0.8"] + ["0"] * 20 + ["1", "0", "0"]) + " 0.1 -0.1 0.2"
robustness.PROBLEMS.update({
    "chain6": dict(model="models/chain.irk", horizon=1, input=CHAIN6_INPUT, ref=None, reference_steps=4000,
                   consts=["--const", "N=6"], source="chain of 6 masses (27 states)"),
    "dense": dict(model="tests/models/dense.irk", horizon=1, input="0 " + " ".join(["1"] * 20) + " 0.5", ref=None,
                  reference_steps=4000, reference_method="gl4", consts=["--const", "N=20"],
                  source="dense 20 states (gl4: 40 unknowns)"),
})


def build(args, name, method, steps, level, sens="ift-r"):
    p = robustness.PROBLEMS[name]
    d = tempfile.mkdtemp(prefix="wp_", dir=args.work)
    gen = subprocess.run([args.irkgen, os.path.join(ROOT, p["model"]), "-o", d, "--prefix", "w_", "--emit-driver",
                          "--method", method, "--steps", str(steps), "--horizon", repr(p["horizon"]), "--sens", sens,
                          *p.get("consts", [])], capture_output=True, text=True)
    if gen.returncode != 0:
        raise RuntimeError(gen.stderr.strip())
    subprocess.run("cc {1} {0}/*.c -lm -o {0}/driver".format(d, level), shell=True, check=True)
    return d


def end_state(args, name, method, steps):
    d = build(args, name, method, steps, "-O0")
    out = subprocess.run(os.path.join(d, "driver"), input=robustness.PROBLEMS[name]["input"], capture_output=True,
                         text=True).stdout
    subprocess.run(["rm", "-rf", d])
    values = []
    for line in out.splitlines():
        f = line.split()
        if f and f[0] == "status" and f[1] != "0":
            return None
        if f and f[0] in ("x", "z"):
            values += [float(v) for v in f[1:]]
    return values or None


def reference(args, name):
    p = robustness.PROBLEMS[name]
    if p["ref"] is not None:
        return p["ref"]
    d = tempfile.mkdtemp(prefix="wpref_", dir=args.work)
    subprocess.run([args.irkgen, os.path.join(ROOT, p["model"]), "-o", d, "--prefix", "w_", "--emit-driver",
                    "--method", p.get("reference_method", "radau5"), "--steps", str(p["reference_steps"]), "--horizon", repr(p["horizon"]),
                    "--sens", "none", "--newton", "8", "--newton-recover", "20", *p.get("consts", [])], check=True)
    subprocess.run("cc -O1 {0}/*.c -lm -o {0}/driver".format(d), shell=True, check=True)
    out = subprocess.run(os.path.join(d, "driver"), input=p["input"], capture_output=True, text=True).stdout
    values = []
    for line in out.splitlines():
        f = line.split()
        if f[0] in ("x", "z"):
            values += [float(v) for v in f[1:]]
    return values


def fewest_steps(args, name, method, ref):
    """The fewest steps reaching ACCURACY (None above --max-steps), and the error there;
    (None, message) when the generator refuses the method."""
    try:
        end_state(args, name, method, 1)
    except RuntimeError as refusal:
        return None, str(refusal).split(":")[1].strip() if ":" in str(refusal) else str(refusal)
    cache = {}

    def error(n):
        if n not in cache:
            x = end_state(args, name, method, n)
            cache[n] = float("inf") if x is None else robustness.errors(x, ref)[0]
        return cache[n]

    n = find_step_counts.fewest_steps(error, ACCURACY, args.max_steps)
    return (None, error(args.max_steps)) if n is None else (n, error(n))


def time_call(args, d, name, steps):
    out = subprocess.run([os.path.join(d, "driver"), "--bench", str(args.calls)],
                         input=robustness.PROBLEMS[name]["input"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("us_per_call"):
            return float(line.split()[1])
    raise RuntimeError("no timing from " + d)


def target_table(args):
    print("\nOn the Cortex-M4F: single precision, IFT-R, one call of {0} steps over 0.1 s under QEMU mps2-an386 "
          "(instructions per step: the call's divided by {0}), the integrator's text at arm-none-eabi-gcc -O2.\n".format(
              structure_report.TARGET_STEPS))
    print("| model | method | text KB | instructions/step |")
    print("| --- | --- | --- | --- |")
    for name, consts in (("crane", []), ("chain4", ["--const", "N=4"])):
        for method in ("gl4", "esdirk4"):
            out = tempfile.mkdtemp(prefix="wpm4_", dir=args.work)
            error = structure_report.generate(args.irkgen, name, consts, method, None, out, "single",
                                              structure_report.TARGET_STEPS, driver=False)
            if error:
                raise RuntimeError(error)
            obj = os.path.join(out, "m_integrator.o")
            subprocess.run(["arm-none-eabi-gcc"] + structure_report.CPU + ["-O2", "-std=c89", "-ffunction-sections",
                                                                         "-fdata-sections", "-c",
                                                                         os.path.join(out, "m_integrator.c"), "-o", obj],
                           check=True)
            text = subprocess.run(["arm-none-eabi-size", obj], capture_output=True, text=True,
                                  check=True).stdout.splitlines()[-1].split()[0]
            ns = argparse.Namespace(machine="mps2-an386", plugin=args.plugin,
                                    elf=structure_report.firmware(out, name, consts), timeout=300)
            output, instructions, _ = structure_report.qemu_run.measure(ns)
            if "status 0" not in output:
                raise RuntimeError("{} {}: {}".format(name, method, output))
            print("| {} | {} | {:.0f} | {:.0f} |".format(name, method, int(text) / 1024.0,
                                                        instructions / structure_report.TARGET_STEPS), flush=True)
            subprocess.run(["rm", "-rf", out])
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--irkgen", required=True)
    ap.add_argument("--models", default="chain6,dense,hires,pendulum")
    ap.add_argument("--methods", default="esdirk4,gl4,radau5")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--calls", type=int, default=300)
    ap.add_argument("--max-steps", type=int, default=4096)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--work", default=tempfile.gettempdir())
    ap.add_argument("--plugin", help="the QEMU instruction-count plugin: also the Cortex-M4F table")
    ap.add_argument("--no-native", action="store_true", help="only the Cortex-M4F table")
    args = ap.parse_args()
    if args.plugin:
        target_table(args)
    if args.no_native:
        return
    models, methods = args.models.split(","), args.methods.split(",")
    refs = {m: reference(args, m) for m in models}
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        found = {(m, k): pool.submit(fewest_steps, args, m, k, refs[m]) for m in models for k in methods}
        found = {key: f.result() for key, f in found.items()}
    print("State error {:g} at T with IFT-R sensitivities, default iterations; -O2, the driver's --bench "
          "({} calls), {} interleaved rounds; µs per call the median over the rounds.\n".format(
              ACCURACY, args.calls, args.rounds))
    print("| model | " + " | ".join("{0} steps | {0} error | {0} µs/call".format(k) for k in methods) +
          " | esdirk4 / faster other (range) |")
    print("| --- " * (1 + 3 * len(methods) + 1) + "|")
    for m in models:
        binaries = {k: build(args, m, k, found[(m, k)][0], "-O2") for k in methods if found[(m, k)][0]}
        times = {k: [] for k in binaries}
        ratios = []
        for _ in range(args.rounds):
            for k, d in binaries.items():
                times[k].append(time_call(args, d, m, found[(m, k)][0]))
            others = [times[k][-1] for k in binaries if k != "esdirk4"]
            if "esdirk4" in binaries and others:
                ratios.append(times["esdirk4"][-1] / min(others))
        cells = []
        for k in methods:
            n, e = found[(m, k)]
            if n is None and isinstance(e, str):
                cells += ["refused", "-", "-"]
            elif n is None:
                cells += ["not within {}".format(args.max_steps), "{:.1e}".format(e), "-"]
            else:
                cells += [str(n), "{:.1e}".format(e), "{:.1f}".format(statistics.median(times[k]))]
        ratio = "{:.2f} ({:.2f}-{:.2f})".format(statistics.median(ratios), min(ratios), max(ratios)) if ratios else "-"
        print("| {} | {} | {} |".format(m, " | ".join(cells), ratio), flush=True)
        for d in binaries.values():
            subprocess.run(["rm", "-rf", d])


if __name__ == "__main__":
    main()
