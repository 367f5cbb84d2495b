#!/usr/bin/env python3
"""Structure exploitation in the Newton systems (issue 14): every shipped model and
implicit method generated with --structure none (every block factorised whole) and
with the default --structure eliminate (constant rows eliminated, minimum-degree
order), side by side.

Table 1, per model and method (double precision, 10 steps over 0.1 s, IFT-R):
the run-time LU sizes, the source KB, the estimated floating-point operations per
step (irkgen --report) and the native time per step at -O2 (the generated driver's
--bench: per copy of each binary the fastest of --runs interleaved runs of both
structures, then the median over --copies copies; a copy's code lands on other
physical pages, which on this machine moved an identical binary's time by up to
15% for as long as it stayed in the page cache).

Table 2, gl4 in single precision with sensitivities (the firmware case):
arm-none-eabi-gcc -O2 (Cortex-M4F flags) compile time and peak memory, the text
KB, and the instructions per step under QEMU mps2-an386 with the project's plugin
(one call of 4 steps between the firmware's markers, divided by 4).

  python3 bench/structure_report.py --build build [--runs 3] [--copies 3] [--models crane,chain4]
      [--methods gl4] [--target-models crane,chain5] [--no-native] [--no-target]
      [--baseline OLD_BUILD/generator/irkgen]

Needs the build's irkgen and, for table 2, its tests/qemu/insn_count.so.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "qemu"))
sys.path.insert(0, os.path.join(ROOT, "tests", "contract"))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import budget  # noqa: E402  (the models' scenarios)
import split_cost  # noqa: E402
import run as qemu_run  # noqa: E402

MODELS = [("crane", []), ("powerkite", []), ("vanderpol", []), ("pendulum", []), ("kite_dae", []),
          ("chain3", ["--const", "N=3"]), ("chain4", ["--const", "N=4"]), ("chain5", ["--const", "N=5"]),
          ("chain6", ["--const", "N=6"]), ("quadrotor", [])]
METHODS = ["gl2", "gl4", "gl6", "radau5"]
STRUCTURES = ["none", "eliminate"]
STEPS = 10
TARGET_STEPS = 4
CPU = split_cost.CPU


def model_file(name):
    return budget.model_path("chain" if name.startswith("chain") else name)


def scenario(name, consts):
    """t0, x0, z0, u, p as numbers; the chain's rest position for its N."""
    if not name.startswith("chain"):
        return [float(v) for v in budget.scenario(name).split()]
    n = int(consts[1].split("=")[1])
    free = n - 2
    p = [[(j + 1) / (n - 1) if k == 0 else 0.0 for j in range(free)] for k in range(3)]
    x0 = [v for row in p for v in row] + [0.0] * (3 * free) + [1.0, 0.0, 0.0]
    return [0.0] + x0 + [0.1, -0.1, 0.2]


def lu_sizes(header):
    """The run-time blocks' LU sizes from the lu member's comment: {a b; c eliminated} x STAGES."""
    text = open(header).read()
    stages = int(re.search(r"#define \w+_STAGES (\d+)", text).group(1))
    m = re.search(r"block-triangular over (.*?) \(\{\} factorised", text, re.S)
    if not m:
        return "-"
    sizes = [len(group.split(";")[0].split()) * stages for group in re.findall(r"\{([^{}]*)\}", m.group(1))]
    return "+".join(str(s) for s in sizes) or "-"


def generate(irkgen, name, consts, method, structure, out, precision="double", steps=STEPS, driver=True):
    """structure None: a generator from before --structure (--baseline)."""
    args = [irkgen, model_file(name), "-o", out, "--prefix", "m_", "--method", method, "--steps", str(steps),
            "--precision", precision] + (["--structure", structure] if structure else []) + consts + \
        (["--emit-driver"] if driver else [])
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        return r.stderr.strip().splitlines()[-1]
    return None


def flops_per_step(irkgen, name, consts, method, structure):
    out = subprocess.run([irkgen, model_file(name), "--report", "--method", method, "--steps", str(STEPS)] +
                         (["--structure", structure] if structure else []) + consts, capture_output=True, text=True).stdout
    m = re.search(r"floating point\s+\d+ operations per call, (\d+) per step", out)
    return int(m.group(1)) if m else None


def bench(exe, inputs, count):
    out = subprocess.run([exe, "--bench", str(count)], input=inputs, capture_output=True, text=True).stdout
    return float(re.search(r"us_per_step (\S+)", out).group(1))


def native_table(args, irkgen, work):
    # (label, generator, --structure): with --baseline, the code first
    variants = ([("issue", args.baseline, None)] if args.baseline else []) + [(s, irkgen, s) for s in STRUCTURES]
    labels = [v[0] for v in variants]
    print("## Per model and method: double precision, {} steps over 0.1 s, IFT-R\n".format(STEPS))
    print("Run-time LU sizes (one per block), source KB, estimated flops per step (irkgen --report) and "
          "native µs per step (-O2, the median over {} copies of each binary of the fastest of {} interleaved "
          "runs), {}.\n".format(
              args.copies, args.runs, " → ".join(("the generator of --baseline" if l == "issue" else "--structure " + l)
                                    for l in labels)))
    print("| model | method | LU sizes | source KB | flops/step | µs/step | speed-up |" +
          (" against the baseline |" if args.baseline else ""))
    print("| --- | --- | --- | --- | --- | --- | --- |" + (" --- |" if args.baseline else ""))
    refused = []
    for name, consts in args.models:
        inputs = " ".join(repr(v) for v in scenario(name, consts))
        for method in args.methods:
            row = {}
            for label, generator, structure in variants:
                out = os.path.join(work, "{}_{}_{}".format(name, method, label))
                error = generate(generator, name, consts, method, structure, out)
                if error:
                    row[label] = {"error": error}
                    continue
                exe = os.path.join(out, "drv")
                subprocess.run(["gcc", "-O2", "-o", exe, os.path.join(out, "m_integrator.c"),
                                os.path.join(out, "m_driver.c"), "-lm"], check=True)
                size = sum(os.path.getsize(os.path.join(out, f)) for f in ("m_integrator.c", "m_integrator.h"))
                copies = []
                for c in range(args.copies):
                    copies.append("{}.{}".format(exe, c))
                    shutil.copy2(exe, copies[-1])
                once = bench(exe, inputs, 50)
                row[label] = {"copies": copies, "lu": lu_sizes(os.path.join(out, "m_integrator.h")),
                              "kb": size / 1024.0, "flops": flops_per_step(generator, name, consts, method, structure),
                              "count": max(50, int(0.2e6 / (once * STEPS))), "fastest": [float("inf")] * args.copies}
            for _ in range(args.runs):  # interleaved: every variant sees the same machine
                for c in range(args.copies):
                    for label in labels:
                        r = row[label]
                        if "copies" in r:
                            r["fastest"][c] = min(r["fastest"][c], bench(r["copies"][c], inputs, r["count"]))
            for label in labels:
                if "copies" in row[label]:
                    row[label]["us"] = statistics.median(row[label]["fastest"])
            if all("error" in row[s] for s in STRUCTURES):  # the limit is on the unknowns, before any structure
                refused.append("{} {}: {}".format(name, method, row["none"]["error"].replace("irkgen: error: ", "")))
                continue
            def cell(key, fmt):
                return " → ".join(fmt(row[l][key]) if key in row[l] else "refused" for l in labels)
            def speed(base):
                return (" {:.1f}x".format(row[base]["us"] / row["eliminate"]["us"])
                        if "us" in row[base] and "us" in row["eliminate"] else " -")
            print("| {} | {} | {} | {} | {} | {} |{}|".format(
                name, method, cell("lu", str), cell("kb", lambda v: "{:.0f}".format(v)),
                cell("flops", str), cell("us", lambda v: "{:.2f}".format(v)), speed("none")) +
                  ("{}|".format(speed("issue")) if args.baseline else ""), flush=True)
    if refused:
        print("\nRefused by either structure (--max-unknowns bounds the largest run-time block):\n")
        for line in refused:
            print("- " + line.split(":")[0] + ": " + line.split(": ", 1)[1].split(":")[0])


FIRMWARE = """#include "counter.h"
#include "semihost.h"
#include "m_integrator.h"
static m_memory mem;
static m_real x[M_NX], dx[M_NX * M_NW];
static const m_real x0[M_NX] = {%(x0)s};
%(decl)s
int main(void)
{
    int status;
    irkgen_marker_begin();
    irkgen_marker_end();
    irkgen_marker_begin();
    status = m_integrate(&mem, 0, x0, %(args)s);
    irkgen_marker_end();
    semihost_write_count("status", (unsigned long)status);
    return status;
}
"""


def firmware(out, name, consts):
    """main.c calling the integrator once on the model's scenario, and its ELF."""
    header = open(os.path.join(out, "m_integrator.h")).read()
    size = lambda macro: int(re.search(r"#define M_{} (\d+)".format(macro), header).group(1))  # noqa: E731
    nx, nu, np_ = size("NX"), size("NU"), size("NP")
    nz = size("NZ") if "#define M_NZ" in header else 0
    values = scenario(name, consts)[1:]
    x0, z0, u, p = (values[:nx], values[nx:nx + nz], values[nx + nz:nx + nz + nu],
                    values[nx + nz + nu:nx + nz + nu + np_])
    init = lambda v: ", ".join("{!r}f".format(float(a)) for a in v)  # noqa: E731
    decl, args = [], []
    if nz:
        decl += ["static m_real z[M_NZ], dz[M_NZ * M_NW];", "static const m_real z0[M_NZ] = {%s};" % init(z0)]
        args.append("z0")
    for label, v in (("u", u), ("p", p)):
        if v:
            decl.append("static const m_real %s[%d] = {%s};" % (label, len(v), init(v)))
            args.append(label)
        else:
            args.append("0")
    args += ["x", "dx"] + (["z", "dz"] if nz else [])
    main = os.path.join(out, "main.c")
    open(main, "w").write(FIRMWARE % {"x0": init(x0), "decl": "\n".join(decl), "args": ", ".join(args)})
    return split_cost.link_firmware(out, [main, os.path.join(out, "m_integrator.o")], os.path.join(out, "firmware.elf"))


def target_table(args, irkgen, plugin, work):
    print("\n## gl4, single precision, IFT-R: the Cortex-M4F build\n")
    print("arm-none-eabi-gcc -O2 of the integrator (seconds, peak MB), its text KB, and instructions per step "
          "under QEMU mps2-an386 (one call of {} steps, divided by {}), --structure none → eliminate.\n".format(
              TARGET_STEPS, TARGET_STEPS))
    print("| model | source KB | compile s | compile MB | text KB | instructions/step | fewer by |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, consts in args.target_models:
        row = {}
        for structure in STRUCTURES:
            out = os.path.join(work, "m4_{}_{}".format(name, structure))
            error = generate(irkgen, name, consts, "gl4", structure, out, "single", TARGET_STEPS, driver=False)
            if error:
                row[structure] = None
                continue
            source = os.path.join(out, "m_integrator.c")
            start = time.monotonic()
            timed = subprocess.run(["/usr/bin/time", "-f", "%M", "arm-none-eabi-gcc"] + CPU +
                                   ["-O2", "-std=c89", "-ffunction-sections", "-fdata-sections", "-c", source, "-o",
                                    os.path.join(out, "m_integrator.o")], capture_output=True, text=True, check=True)
            seconds = time.monotonic() - start
            text = subprocess.run(["arm-none-eabi-size", os.path.join(out, "m_integrator.o")], capture_output=True,
                                  text=True, check=True).stdout.splitlines()[-1].split()[0]
            ns = argparse.Namespace(machine="mps2-an386", plugin=plugin, elf=firmware(out, name, consts), timeout=300)
            output, instructions, _ = qemu_run.measure(ns)
            if "status 0" not in output:
                raise RuntimeError("{} {}: {}".format(name, structure, output))
            row[structure] = {"kb": (os.path.getsize(source) + os.path.getsize(source[:-1] + "h")) / 1024.0,
                              "s": seconds, "mb": int(timed.stderr.strip().splitlines()[-1]) / 1024.0,
                              "text": int(text) / 1024.0, "insn": instructions / TARGET_STEPS}
        def cell(key, fmt):
            return " → ".join(fmt(row[s][key]) if row[s] else "refused" for s in STRUCTURES)
        fewer = ("{:.1f}x".format(row["none"]["insn"] / row["eliminate"]["insn"])
                 if row["none"] and row["eliminate"] else "-")
        print("| {} | {} | {} | {} | {} | {} | {} |".format(
            name, cell("kb", lambda v: "{:.0f}".format(v)), cell("s", lambda v: "{:.1f}".format(v)),
            cell("mb", lambda v: "{:.0f}".format(v)), cell("text", lambda v: "{:.0f}".format(v)),
            cell("insn", lambda v: "{:.0f}".format(v)), fewer), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--copies", type=int, default=3)
    ap.add_argument("--models", default=",".join(n for n, _ in MODELS))
    ap.add_argument("--target-models", default=",".join(n for n, _ in MODELS if n != "chain6"),
                    help="table 2's models (the 6-mass chain's whole blocks take arm-none-eabi-gcc many minutes)")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--no-target", action="store_true", help="skip table 2")
    ap.add_argument("--no-native", action="store_true", help="skip table 1")
    ap.add_argument("--baseline", help="table 1 also times the code of this irkgen binary (e.g. the one the "
                    "issue measured, before --structure existed), as a first variant")
    args = ap.parse_args()
    known = dict(MODELS)
    args.models = [(n, known[n]) for n in args.models.split(",")]
    args.target_models = [(n, known[n]) for n in args.target_models.split(",")]
    args.methods = args.methods.split(",")
    irkgen = os.path.join(args.build, "generator", "irkgen")
    with tempfile.TemporaryDirectory() as work:
        if not args.no_native:
            native_table(args, irkgen, work)
        if not args.no_target:
            target_table(args, irkgen, os.path.join(args.build, "tests", "qemu", "insn_count.so"), work)


if __name__ == "__main__":
    main()
