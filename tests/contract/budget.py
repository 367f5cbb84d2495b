#!/usr/bin/env python3
"""irkgen --report against the real figures: for each configuration below,
the estimated source, RAM of the memory struct, flash (text) per Cortex-M
core class and precision, and floating-point operations per call, beside
what generating, cross-compiling (arm-none-eabi-gcc -O2, the boards' flags)
and running (natively, with tests/support/counted_real.h as the real type)
give. Prints one table; with --check exits 1 unless every estimate is within
a factor of --factor (1.5) of its figure.

The flash weights of codegen/budget/budget.cpp were fitted on CALIBRATION
(--calibrate prints the table and the fit); the test checks CHECKED, other
models, methods and options.

  python3 tests/contract/budget.py --irkgen build/generator/irkgen [--check] [--calibrate] [--jobs 2]
"""
import argparse
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COUNTED = os.path.join(ROOT, "tests", "support", "counted_real.h")

# (model, irkgen options): small and large, ODE and DAE, every sensitivity
# scheme, LU and QR, continuous output, explicit and implicit.
CALIBRATION = [
    ("crane", "--method gl4 --steps 4"),
    ("crane", "--method erk4 --steps 4"),
    ("crane", "--method radau5 --sens none"),
    ("crane", "--method gl4 --sens fd"),
    ("crane", "--method gl4 --linear-solver qr"),
    ("vanderpol", "--method gl2 --steps 4"),
    ("powerkite", "--method gl4 --steps 2"),
    ("pendulum", "--method radau5 --output forces:4"),
    ("pendulum", "--method gl4 --sens ift"),
    ("kite_dae", "--method gl4"),
    ("test:smooth", "--method gl6 --sens ind-ad"),
    ("chain", "--method gl2 --const N=4"),
]
CHECKED = [
    ("crane", "--method radau3 --steps 2"),
    ("vanderpol", "--method gl6 --sens ift --steps 2"),
    ("crane", "--method erk2 --sens none"),
    ("vanderpol", "--method radau5 --sens ind-ad"),
    ("vanderpol", "--method gl4 --sens fd"),
    ("test:smooth", "--method gl2 --linear-solver qr --steps 3"),
    ("test:mass_matrix", "--method gl4"),
    ("test:fully_implicit", "--method radau3 --steps 2"),
    ("powerkite", "--method erk4"),
    ("chain", "--method gl4 --const N=3"),
    ("crane", "--method gl4 --steps 2 --output load:5"),
    ("pendulum", "--method gl2 --output forces:3"),
]
# Cross-compiled per core class and precision: (label, flags, precision,
# the --report row and column it is checked against).
TARGETS = [
    ("M4F single", ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"], "single", "Cortex-M4F"),
    ("M4F double", ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"], "double", "Cortex-M4F"),
    ("M7 double", ["-mcpu=cortex-m7", "-mthumb", "-mfpu=fpv5-d16", "-mfloat-abi=hard"], "double", "Cortex-M7"),
    ("M3 single", ["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"], "single", "Cortex-M3"),
    ("M33 single", ["-mcpu=cortex-m33", "-mthumb", "-mfpu=fpv5-sp-d16", "-mfloat-abi=hard"], "single", "Cortex-M33"),
    ("M55 double", ["-mcpu=cortex-m55", "-mthumb", "-mfloat-abi=hard"], "double", "Cortex-M55"),
]


def model_path(name):
    if name.startswith("test:"):
        return os.path.join(ROOT, "tests", "models", name[5:] + ".irk")
    return os.path.join(ROOT, "models", name + ".irk")


def scenario(name):
    """t0, x0, z0, u, p of tests/support/model_scenarios.h, as the driver reads them."""
    text = open(os.path.join(ROOT, "tests", "support", "model_scenarios.h")).read()
    key = name.split(":")[-1]
    m = re.search(r'model == "{}"[^\n]*\n?\s*return (\{{.*?\}});'.format(key), text, re.S)
    groups = re.findall(r"\{([^{}]*)\}", m.group(1))
    values = [[v.strip() for v in g.split(",") if v.strip()] for g in groups]
    x0, u, p = values[0], values[1], values[2]
    z0 = values[3] if len(values) > 3 else []
    numbers = [str(eval(v)) for v in x0 + z0 + u + p]  # "1.0 / 3" in the chain's
    return " ".join(["0"] + numbers)


def report(irkgen, model, options):
    out = subprocess.run([irkgen, model_path(model), "--report"] + options.split(), check=True,
                         capture_output=True, text=True).stdout
    code = re.search(r"unrolled code\s+(\d+) arithmetic terms, (\d+) pivot", out)
    figures = {"source": int(re.search(r"source\s+(\d+)", out).group(1)),
               "flops": int(re.search(r"floating point\s+(\d+)", out).group(1)),
               "terms": int(code.group(1)), "pivoting": int(code.group(2))}
    for label, single, double in re.findall(r"^  (RAM, memory struct|flash, [\w-]+)\s+(\d+)\s+(\d+)", out, re.M):
        figures[(label, "single")] = int(single)
        figures[(label, "double")] = int(double)
    return figures


def measure(irkgen, model, options, work):
    """The real figures of one configuration."""
    real = {}
    for precision in ("single", "double"):
        out = os.path.join(work, precision)
        subprocess.run([irkgen, model_path(model), "-o", out, "--prefix", "m_", "--precision", precision,
                        "--emit-driver"] + options.split(), check=True)
        header, source = os.path.join(out, "m_integrator.h"), os.path.join(out, "m_integrator.c")
        if precision == "double":
            real["source"] = os.path.getsize(header) + os.path.getsize(source)
        probe = os.path.join(out, "sizeof.c")
        open(probe, "w").write('#include <stdio.h>\n#include "m_integrator.h"\n'
                               'int main(void) { printf("%lu\\n", (unsigned long)sizeof(m_memory)); return 0; }\n')
        subprocess.run(["cc", "-std=c89", "-I", out, probe, "-o", probe + ".exe"], check=True)
        real[("RAM, memory struct", precision)] = int(subprocess.run([probe + ".exe"], check=True,
                                                                    capture_output=True, text=True).stdout)
        for label, flags, target_precision, core in TARGETS:
            if target_precision != precision:
                continue
            obj = os.path.join(out, label.replace(" ", "_") + ".o")
            subprocess.run(["arm-none-eabi-gcc", "-O2", "-std=c89", "-ffunction-sections", "-fdata-sections", "-c",
                            source, "-o", obj] + flags, check=True)
            size = subprocess.run(["arm-none-eabi-size", obj], check=True, capture_output=True, text=True).stdout
            real[("flash, " + core, precision)] = int(size.splitlines()[-1].split()[0])
    # Floating-point operations of one call, double precision, counted.
    out = os.path.join(work, "double")
    header = os.path.join(out, "m_integrator.h")
    text = open(header).read()
    open(header, "w").write(text.replace("typedef double m_real;", "typedef CountedReal m_real;"))
    exe = os.path.join(out, "counted.exe")
    subprocess.run(["g++", "-std=c++17", "-O0", "-w", "-x", "c++", "-include", COUNTED, os.path.join(out, "m_integrator.c"),
                    os.path.join(out, "m_driver.c"), "-o", exe], check=True)
    run = subprocess.run([exe], input=scenario(model), check=True, capture_output=True, text=True)
    if not run.stdout.startswith("status 0"):
        raise RuntimeError("{} {}: the counted call returned {}".format(model, options, run.stdout.split("\n")[0]))
    real["flops"] = int(re.search(r"flops (\d+)", run.stderr).group(1))
    return real


def one(irkgen, config):
    model, options = config
    with tempfile.TemporaryDirectory() as work:
        return config, report(irkgen, model, options), measure(irkgen, model, options, work)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--irkgen", required=True)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--factor", type=float, default=1.5)
    ap.add_argument("--calibrate", action="store_true")
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    args = ap.parse_args()
    configs = CALIBRATION if args.calibrate else CHECKED
    keys = ["source", ("RAM, memory struct", "single"), ("RAM, memory struct", "double"), "flops"]
    keys += [("flash, " + core, precision) for _, _, precision, core in TARGETS]
    names = {k: k if isinstance(k, str) else k[0].replace("flash, ", "").replace(", memory struct", "") + " " + k[1]
             for k in keys}
    print("estimate / real (real figure) per configuration; --check fails outside 1/{0} .. {0}".format(args.factor))
    print("| model | options | " + " | ".join(names[k] for k in keys) + " |")
    print("|" + " --- |" * (len(keys) + 2))
    bad = []
    rows = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for (model, options), est, real in pool.map(lambda c: one(args.irkgen, c), configs):
            rows.append((est, real))
            cells = []
            for k in keys:
                ratio = est[k] / real[k]
                cells.append("{:.2f} ({})".format(ratio, real[k]))
                if not 1 / args.factor <= ratio <= args.factor:
                    bad.append("{} {}: {} estimated {}, real {}".format(model, options, names[k], est[k], real[k]))
            print("| {} | {} | {} |".format(model, options, " | ".join(cells)))
    for b in bad:
        print("outside the factor:", b)
    if args.calibrate:
        for _, _, precision, core in TARGETS:
            fit(rows, ("flash, " + core, precision))
    return 1 if args.check and bad else 0


def fit(rows, key):
    """text = fixed + per_term * terms + per_pivoting * pivoting, minimising the
    largest ratio either way (a grid search: the data are a dozen points)."""
    best = None
    for fixed in range(0, 8001, 250):
        for per_term in [t / 2 for t in range(10, 80)]:
            for per_pivoting in range(0, 300, 10):
                ratios = [(fixed + per_term * est["terms"] + per_pivoting * est["pivoting"]) / real[key]
                          for est, real in rows]
                worst = max(max(ratios), 1 / min(ratios))
                if best is None or worst < best[0]:
                    best = (worst, fixed, per_term, per_pivoting)
    print("fit {} {}: fixed {}, per term {}, per pivoting entry {} (worst ratio {:.2f})".format(
        key[0], key[1], best[1], best[2], best[3], best[0]))


if __name__ == "__main__":
    sys.exit(main())
