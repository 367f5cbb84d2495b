"""Estimated cycle counts from an instruction histogram.

An ESTIMATE, not a measurement: each mnemonic is charged the issue cycles the
Arm Technical Reference Manuals give, with no model of pipeline interlocks,
wait states, dual issue or branch prediction:
  Cortex-M3/M4: Cortex-M4 TRM (ARM DDI 0439B) table 3-1 "Cortex-M4 instruction
    set summary" and, for the FPU, table 7-1 "FPU instruction set"; the M3
    integer timings are the same.
  Cortex-M33: the M4's. Its TRM (ARM 100230) gives no per-instruction table;
    its pipeline is the M4's three stages, and LLVM schedules both with one
    model (CortexM4Model). FPv5's fused multiply-add is charged as the M4's.
  Cortex-M7: Cortex-M7 TRM (ARM DDI 0489) instruction timing chapter, single
    issue assumed (the M7 dual-issues many pairs, so real counts are lower).
  Cortex-M55: integer instructions as the M4's; single-precision FP one cycle
    (pipelined); double-precision FP at the latencies of LLVM's Cortex-M55
    model (ARMScheduleM55.td: add 15, multiply 21, fused multiply-add 24,
    divide and square root 30), charged in full because the M55 computes
    double precision iteratively; MVE instructions two cycles (two beats).
Where the estimate is weakest: dual issue (the M7 pairs most integer and
load/store instructions, the M55 pairs 16-bit moves, adds and branches with
another: both run faster than charged), the M55's MVE beats (two
instructions on different pipes overlap their beats, charged here as if they
did not), its double-precision latencies (an independent instruction may
issue behind one, charged here as if it could not), and the scalar and MVE
forms of one mnemonic (vfma.f32 on s or q registers), which the plugin's
histogram does not tell apart: charged as scalar.
Branches are charged as taken (1 + a 2-cycle refill on M3/M4/M33/M55, 1 on
M7 with its predictor); load/store multiple 1 + N for the N words the plugin
records ("vldmia/1", "push/4"; N = 4 when a mnemonic has no count); integer
division the middle of its 2-12 range.
"""
import re

# The column of each core in _TABLE: M3, M4 and M33 share the M4's timings.
_COLUMN = {"cortex-m3": 0, "cortex-m4": 0, "cortex-m33": 0, "cortex-m7": 1, "cortex-m55": 2}

# (pattern over the mnemonic, cycles on M3/M4/M33, on M7, on M55); None where
# the core has no such instruction (charged 1, as the histogram cannot hold one).
_TABLE = [
    (r"^(vdiv)\.f32$", 14, 14, 16),
    (r"^(vdiv)\.f64$", None, 30, 30),
    (r"^(vsqrt)\.f32$", 14, 14, 16),
    (r"^(vsqrt)\.f64$", None, 30, 30),
    (r"^v(n?ml[as]|fm[as]|fnm[as])\.f32$", 3, 1, 1),
    (r"^v(n?ml[as]|fm[as]|fnm[as])\.f64$", None, 2, 24),
    (r"^v(mul|nmul)\.f64$", None, 1, 21),
    (r"^v(add|sub)\.f64$", None, 1, 15),
    (r"^v(add|sub|mul|nmul|neg|abs|cmpe?|cvt.*|mov(\.f32|\.f64)?|mrs|msr|sel.*|maxnm.*|minnm.*)(\.f32|\.f64)?$",
     1, 1, 1),
    (r"^v(ldr|str)$", 2, 1, 1),
    (r"^v(ldr|str)[bhwd]\.", None, None, 2),
    (r"^(vctp|vpst|vpt|vpsel|vdup|vaddv|vaddlv)", None, None, 2),
    (r"^v(push|pop|ldm.*|stm.*)$", 5, 5, 5),
    (r"^(ldm.*|stm.*|push|pop)$", 5, 5, 5),
    (r"^(ldrd|strd)$", 3, 2, 3),
    (r"^(ldr|ldrb|ldrh|ldrsb|ldrsh|ldrex.*)$", 2, 1, 2),
    (r"^(str|strb|strh|strex.*)$", 1, 1, 1),
    (r"^(udiv|sdiv)$", 7, 7, 7),
    (r"^(mla|mls|smlal|umlal)$", 2, 1, 2),
    (r"^(b|bl|blx|bx)$", 3, 1, 3),
    (r"^(b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)|cbn?z)$", 2, 1, 2),
    (r"^it[te]*$", 1, 1, 1),
]


def cycles(mnemonic, core):
    """Cycles charged to one execution of mnemonic on core (cortex-m3, -m4, -m33, -m7 or -m55)."""
    if core not in _COLUMN:
        raise ValueError("no cycle model for core {!r} (qemu/cycles.py knows {})".format(core, ", ".join(_COLUMN)))
    if "/" in mnemonic:  # load/store multiple with its word count
        return 1 + int(mnemonic.split("/")[1])
    column = _COLUMN[core]
    for row in _TABLE:
        if re.match(row[0], mnemonic):
            value = row[1 + column]
            return 1 if value is None else value
    return 1  # data processing, moves, multiplies, compares: single cycle


def estimate(histogram, core):
    """Total estimated cycles of a {mnemonic: count} histogram."""
    return sum(count * cycles(name, core) for name, count in histogram.items())
