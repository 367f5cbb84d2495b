#!/usr/bin/env python3
"""Runs an irkgen test firmware under qemu-system-arm, as ctest uses it.

The firmware (target/firmware.c) prints its results over semihosting and exits
0 only if they agree with the native build of the same generated code. This
runner adds a timeout, the exact instruction count of the integrate call from
the project's TCG plugin (qemu/plugin/insn_count.c, minus the empty region
that measures the markers' overhead), an estimated cycle count (qemu/cycles.py)
and, on request:
  --repeat N       N runs must give identical counts and histograms;
  --baseline FILE  the count must not exceed the committed baseline by more
                   than 5% (IRKGEN_REFRESH_BASELINE=1 rewrites the entry);
  --worst-bound    the estimated cycles of a --worst-path firmware are at
                   most the header's <PREFIX>WORST_CYCLES_<core> bound, and
                   the bound at most twice them (a bound one can plan with);
  --symbols-only   no allocator linked; no double-precision helper (__aeabi_d*)
                   in a single-precision firmware on a board without a
                   double-precision FPU (on the Cortex-M7, newlib's own sinf
                   converts through double, in hardware there); the
                   worst-case stack of <prefix>integrate (call graph from
                   -fcallgraph-info=su) within 1 KiB + 48 NK sizeof(real).
"""
import argparse
import fcntl
import os
import re
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycles  # noqa: E402
import firmware_info  # noqa: E402

TOLERANCE = 1.05


def symbols(elf):
    out = subprocess.run(["arm-none-eabi-nm", elf], check=True, capture_output=True, text=True).stdout
    table = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3:
            table[parts[2]] = int(parts[0], 16)
        elif len(parts) == 2:
            table[parts[1]] = None
    return table


def run_qemu(args, elf, syms):
    with tempfile.TemporaryDirectory() as tmp:
        counts_file = os.path.join(tmp, "counts.txt")
        plugin = "{},begin={:#x},end={:#x},out={}".format(
            args.plugin, syms["irkgen_marker_begin"], syms["irkgen_marker_end"], counts_file)
        cmd = ["qemu-system-arm", "-machine", args.machine, "-nographic", "-monitor", "none", "-serial", "none",
               "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel", elf,
               "-plugin", plugin]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
        except subprocess.TimeoutExpired:
            sys.exit("FAIL: {} did not finish within {} s".format(elf, args.timeout))
        regions = {}
        if os.path.exists(counts_file):
            for line in open(counts_file):
                f = line.split()
                r = int(f[1])
                regions.setdefault(r, {"total": 0, "histogram": {}})
                if f[2] == "instructions":
                    regions[r]["total"] = int(f[3])
                else:
                    regions[r]["histogram"][f[3]] = int(f[4])
    return proc.returncode, proc.stdout + proc.stderr, regions


def decode(words, size):
    """Values from the firmware's hex words (two per double, low word first)."""
    ints = [int(w, 16) for w in words]
    if size == 4:
        return [struct.unpack("<f", struct.pack("<I", v))[0] for v in ints]
    return [struct.unpack("<d", struct.pack("<II", ints[i], ints[i + 1]))[0] for i in range(0, len(ints), 2)]


def parse(output, double):
    result = {}
    for line in output.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] in ("x", "dx", "z", "dz", "adj", "error_x", "error_dx"):
            result[f[0]] = decode(f[1:], 8 if double else 4)
        elif f[0] in ("status", "ticks", "stack_bytes"):
            result[f[0]] = int(f[1])
    return result


def net_region(regions, r):
    """Region r's instructions and histogram less those of region 0, the
    empty region that measures the markers' own overhead."""
    histogram = dict(regions[r]["histogram"])
    for name, count in regions[0]["histogram"].items():
        histogram[name] = histogram.get(name, 0) - count
    return regions[r]["total"] - regions[0]["total"], histogram


def measure(args):
    syms = symbols(args.elf)
    code, output, regions = run_qemu(args, args.elf, syms)
    if code != 0:
        sys.exit("FAIL: firmware exited with {}\n{}".format(code, output))
    if 0 not in regions or 1 not in regions:
        sys.exit("FAIL: the plugin saw no marked region\n" + output)
    instructions, histogram = net_region(regions, 1)
    return output, instructions, histogram


def measure_built(qemu_dir, board, name, timeout=120):
    """measure() for the firmware `name` of a board built by tests/qemu; also
    returns the board's info (qemu/firmware_info.py)."""
    import firmware_info
    cross = os.path.join(qemu_dir, board)
    info = firmware_info.board(cross)
    args = argparse.Namespace(machine=info["machine"], plugin=os.path.join(qemu_dir, "insn_count.so"),
                              elf=os.path.join(cross, "target", name + ".elf"), timeout=timeout)
    return measure(args) + (info,)


def baseline_key(args):
    return "{} {}".format(args.board, os.path.basename(args.elf))


def check_baseline(args, instructions):
    key = baseline_key(args)
    with open(args.baseline, "a+") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        f.seek(0)
        lines = [l for l in f.read().splitlines() if l.strip()]
        entries = {" ".join(l.split()[:2]): int(l.split()[2]) for l in lines if not l.startswith("#")}
        if os.environ.get("IRKGEN_REFRESH_BASELINE"):
            entries[key] = instructions
            header = [l for l in lines if l.startswith("#")]
            f.seek(0)
            f.truncate()
            f.write("\n".join(header + ["{} {}".format(k, v) for k, v in sorted(entries.items())]) + "\n")
            print("baseline {}: {} (refreshed)".format(key, instructions))
            return
    if key not in entries:
        sys.exit("FAIL: no baseline for '{}'; refresh it on purpose: IRKGEN_REFRESH_BASELINE=1 ctest -L qemu".format(key))
    limit = entries[key] * TOLERANCE
    print("baseline {}: {} (this run {}, limit {:.0f})".format(key, entries[key], instructions, limit))
    if instructions > limit:
        sys.exit("FAIL: {} instructions exceed the baseline {} by more than 5%".format(instructions, entries[key]))


# The header's name of each core of qemu/cycles.py (the Cortex-M4 boards have the FPU).
BOUND_MACRO = {"cortex-m3": "CORTEX_M3", "cortex-m4": "CORTEX_M4F", "cortex-m33": "CORTEX_M33",
               "cortex-m7": "CORTEX_M7", "cortex-m55": "CORTEX_M55"}


def built_firmware(elf):
    """(cross build, firmware name, its integrator's header) of a firmware tests/qemu built."""
    cross = os.path.dirname(os.path.dirname(os.path.abspath(elf)))
    name = os.path.basename(elf)[:-len(".elf")]
    return cross, name, os.path.join(cross, "target", name, name + "_integrator.h")


def worst_cycles_bound(elf, core):
    """The header's <PREFIX>WORST_CYCLES_<core> of a firmware tests/qemu built."""
    _, name, header = built_firmware(elf)
    return firmware_info.header_macro(header, name.upper() + "_WORST_CYCLES_" + BOUND_MACRO[core])


def check_worst_bound(args, estimated):
    bound = worst_cycles_bound(args.elf, args.core)
    print("worst path: {} estimated cycles, bound {} ({:.2f}x)".format(estimated, bound, bound / estimated))
    if not estimated <= bound <= 2 * estimated:
        sys.exit("FAIL: the worst path's {} estimated cycles and the bound {} are not within 1x..2x".format(
            estimated, bound))


def check_symbols(args):
    syms = symbols(args.elf)
    allocators = [s for s in syms if s in ("malloc", "calloc", "realloc", "free", "_malloc_r", "_sbrk")]
    if allocators:
        sys.exit("FAIL: allocator linked: " + " ".join(allocators))
    if "_single" in os.path.basename(args.elf) and args.fpu != "double":
        helpers = sorted(s for s in syms if s.startswith("__aeabi_d") or s in ("__adddf3", "__muldf3", "__divdf3"))
        if helpers:
            sys.exit("FAIL: double-precision helpers in a single-precision firmware: " + " ".join(helpers))
    print("ok: no allocator, no double helper in single precision ({} symbols)".format(len(syms)))
    cross, name, header = built_firmware(args.elf)
    stack, _ = firmware_info.worst_case_stack(cross, name, name + "_integrate")
    bound = firmware_info.stack_bound(header, name.upper() + "_")
    if not 0 < stack <= bound:
        sys.exit("FAIL: worst-case stack of {}_integrate is {} bytes, the documented bound {}".format(name, stack, bound))
    print("ok: worst-case stack {} bytes <= bound {} (1 KiB + 48 NK sizeof(real))".format(stack, bound))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--board", required=True)
    p.add_argument("--machine", required=True)
    p.add_argument("--core", required=True)
    p.add_argument("--elf", required=True)
    p.add_argument("--plugin", required=True)
    p.add_argument("--fpu", default="single")
    p.add_argument("--baseline")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--symbols-only", action="store_true")
    p.add_argument("--worst-bound", action="store_true")
    p.add_argument("--timeout", type=float, default=60)
    args = p.parse_args()
    if args.symbols_only:
        check_symbols(args)
        return
    runs = [measure(args) for _ in range(args.repeat)]
    output, instructions, histogram = runs[0]
    for _, other_instructions, other_histogram in runs[1:]:
        if other_instructions != instructions or other_histogram != histogram:
            sys.exit("FAIL: instruction counts differ between runs: {} vs {}".format(instructions, other_instructions))
    sys.stdout.write(output)
    print("instructions {}".format(instructions))
    estimated = cycles.estimate(histogram, args.core)
    print("estimated_cycles {} ({}, timings of qemu/cycles.py; an estimate)".format(estimated, args.core))
    if args.repeat > 1:
        print("ok: {} runs gave identical counts".format(args.repeat))
    if args.baseline:
        check_baseline(args, instructions)
    if args.worst_bound:
        check_worst_bound(args, estimated)


if __name__ == "__main__":
    main()
