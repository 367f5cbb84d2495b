#!/usr/bin/env python3
"""The status matrix: target/status_matrix.c under every optimisation flag set.

  flag_matrix.py native --cc gcc --target DIR --work DIR --precision double
                 --sources A.c ... --flag-set 'O2|-O2' ...
      compiles the program and its integrators with each flag set and runs it;
  flag_matrix.py qemu --machine M --plugin P --elf-dir DIR --precision single
                 --flag-set 'O2|-O2' ...
      runs the firmware status_<tag>.elf of each flag set (built by the cross
      build, target/CMakeLists.txt) under qemu-system-arm.

The first flag set is the reference. It must give the expected status of
every scenario; every other set must give the same statuses, and results
within TOLERANCE of the reference's. Prints one row per flag set: statuses,
the largest relative difference, and under QEMU the instructions of the crane
gl4 call (tests/contract/status_matrix.cmake lists the integrators and flags).
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "qemu"))
import run as qemu_run  # noqa: E402  (qemu/run.py: the QEMU runner and the firmware's number format)

# What the reference build must return (docs/GENERATED_CODE.md, status codes).
OK, SINGULAR, NONFINITE, INCONSISTENT, BAD_INPUT, NEWTON = 0, 1, 2, 3, 4, 5
EXPECTED = {
    "crane_gl4.nominal": {OK}, "crane_gl4.nan_x0": {BAD_INPUT}, "crane_gl4.minus_inf_u": {BAD_INPUT},
    "crane_gl4.nan_t0": {BAD_INPUT}, "crane_gl4.huge": {NONFINITE, SINGULAR, NEWTON},
    "crane_erk4.nominal": {OK}, "crane_erk4.zero_cable": {NONFINITE},
    "coupled_lu.stable": {OK}, "coupled_lu.singular": {SINGULAR},
    "coupled_qr.stable": {OK}, "coupled_qr.singular": {SINGULAR},
    "vanderpol.diverging": {NEWTON},
    "pendulum.nominal": {OK}, "pendulum.nan_z0": {BAD_INPUT},
    "no_z.singular": {SINGULAR}, "no_z.inconsistent": {INCONSISTENT},
    "smooth_out.nan_output": {NONFINITE},
    "crane_hess.nominal": {OK}, "crane_hess.nan_seed": {BAD_INPUT},
}
# Results against the -O2 build, relative to each array's largest magnitude:
# reassociation and contraction change the rounding, not the method. Double:
# far below the accuracy tests' 1e-6..1e-10 bounds against SUNDIALS; single:
# the accuracy tests' single-versus-double bound.
TOLERANCE = {"double": 1e-10, "single": 1e-4}


def parse_flag_set(text):
    tag, flags = text.split("|", 1)
    return tag, flags.split(",")


def parse(output, precision):
    """{scenario: {"status": n, field: [values]}} from the program's lines."""
    result = {}
    for line in output.splitlines():
        f = line.split()
        if len(f) < 2 or "." not in f[0]:
            continue
        entry = result.setdefault(f[0], {})
        if f[1] == "status":
            entry["status"] = int(f[2])
        else:
            entry[f[1]] = qemu_run.decode(f[2:], 4 if precision == "single" else 8)
    if "done" not in output.split():
        raise RuntimeError("the program did not finish:\n" + output)
    return result


def relative_difference(a, b):
    scale = max([abs(v) for v in b] + [1e-300])
    return max([abs(x - y) / scale for x, y in zip(a, b)] + [0.0])


def compare(reference, other, precision):
    """Problems of `other` against the reference, and its largest difference."""
    problems, worst = [], 0.0
    for scenario, ref in sorted(reference.items()):
        got = other.get(scenario)
        if got is None:
            problems.append("{}: missing".format(scenario))
            continue
        if got.get("status") != ref.get("status"):
            problems.append("{}: status {} where -O2 gives {}".format(scenario, got.get("status"), ref.get("status")))
            continue
        for field, values in ref.items():
            if field == "status":
                continue
            d = relative_difference(got.get(field, []), values)
            if len(got.get(field, [])) != len(values) or not d <= TOLERANCE[precision]:
                problems.append("{} {}: relative difference {:.2e} above {:.0e}".format(
                    scenario, field, d, TOLERANCE[precision]))
            worst = max(worst, d)
    return problems, worst


def check_expected(reference):
    problems = []
    for scenario, statuses in sorted(EXPECTED.items()):
        got = reference.get(scenario, {}).get("status")
        if got not in statuses:
            problems.append("{}: reference status {}, expected {}".format(scenario, got, sorted(statuses)))
    return problems


def build_native(args, tag, flags):
    exe = os.path.join(args.work, "{}-{}-{}".format(args.cc, args.precision, tag))
    dirs = sorted({os.path.dirname(s) for s in args.sources})
    cmd = [args.cc, "-std=c89", "-DIRKGEN_HOSTED"] + flags + [
        "-I" + args.target] + ["-I" + d for d in dirs]
    if args.precision == "single":
        cmd.append("-DSTATUS_MATRIX_SINGLE")
    cmd += [os.path.join(args.target, f) for f in ("status_matrix.c", "semihost.c", "counter.c")]
    cmd += args.sources + ["-lm", "-o", exe]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError("{} does not build:\n{}".format(" ".join(cmd), proc.stderr))
    run = subprocess.run([exe], capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        raise RuntimeError("{} exited with {}:\n{}{}".format(exe, run.returncode, run.stdout, run.stderr))
    return run.stdout, None


def run_firmware(args, tag, _flags):
    elf = os.path.join(args.elf_dir, "status_{}.elf".format(tag))
    ns = argparse.Namespace(machine=args.machine, plugin=args.plugin, elf=elf, timeout=120)
    output, instructions, _ = qemu_run.measure(ns)
    return output, instructions


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mode", choices=["native", "qemu"])
    p.add_argument("--precision", choices=["double", "single"], required=True)
    p.add_argument("--flag-set", action="append", required=True)
    p.add_argument("--cc")
    p.add_argument("--target")
    p.add_argument("--work")
    p.add_argument("--sources", nargs="*", default=[])
    p.add_argument("--machine")
    p.add_argument("--plugin")
    p.add_argument("--elf-dir")
    args = p.parse_args()
    sets = [parse_flag_set(s) for s in args.flag_set]
    if args.mode == "native":
        os.makedirs(args.work, exist_ok=True)
        runner = build_native
    else:
        runner = run_firmware
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        runs = list(pool.map(lambda s: runner(args, *s), sets))
    results = [parse(output, args.precision) for output, _ in runs]
    reference = results[0]
    problems = check_expected(reference)
    what = args.cc if args.mode == "native" else args.machine
    print("{} {}: {} scenarios, statuses {}".format(what, args.precision, len(reference),
                                                    " ".join("{}={}".format(k, v["status"])
                                                             for k, v in sorted(reference.items()))))
    print("{:<18} {:<10} {:>16} {:>22}".format("flags", "statuses", "max rel. diff.", "crane gl4 instructions"))
    for (tag, flags), result, (_, instructions) in zip(sets, results, runs):
        found, worst = compare(reference, result, args.precision)
        problems += ["{}: {}".format(" ".join(flags), f) for f in found]
        counts = "" if instructions is None else str(instructions)
        if instructions is not None and runs[0][1]:
            counts += " ({:+.1f}%)".format(100.0 * (instructions - runs[0][1]) / runs[0][1])
        print("{:<18} {:<10} {:>16.2e} {:>22}".format(tag, "same" if not found else "DIFFER", worst, counts))
    if problems:
        sys.exit("FAIL:\n  " + "\n  ".join(problems))
    print("ok: every flag set gives the reference's statuses and results")


if __name__ == "__main__":
    main()
