"""Estimated cycle counts from an instruction histogram.

An ESTIMATE, not a measurement: each mnemonic is charged the issue cycles the
Arm Technical Reference Manuals give, with no model of pipeline interlocks,
wait states, dual issue or branch prediction:
  Cortex-M3/M4: Cortex-M4 TRM (ARM DDI 0439B) table 3-1 "Cortex-M4 instruction
    set summary" and, for the FPU, table 7-1 "FPU instruction set"; the M3
    integer timings are the same.
  Cortex-M7: Cortex-M7 TRM (ARM DDI 0489) instruction timing chapter, single
    issue assumed (the M7 dual-issues many pairs, so real counts are lower).
Branches are charged as taken (1 + a 2-cycle refill on M3/M4, 1 on M7 with its
predictor); load/store multiple 1 + N for the N words the plugin records
("vldmia/1", "push/4"; N = 4 when a mnemonic has no count); integer division
the middle of its 2-12 range.
"""
import re

# (pattern over the mnemonic, cycles on M3/M4, cycles on M7)
_TABLE = [
    (r"^(vdiv)\.f32$", 14, 14),
    (r"^(vdiv)\.f64$", None, 30),
    (r"^(vsqrt)\.f32$", 14, 14),
    (r"^(vsqrt)\.f64$", None, 30),
    (r"^v(n?ml[as]|fm[as]|fnm[as])\.f32$", 3, 1),
    (r"^v(n?ml[as]|fm[as]|fnm[as])\.f64$", None, 2),
    (r"^v(add|sub|mul|nmul|neg|abs|cmpe?|cvt.*|mov(\.f32|\.f64)?|mrs|msr|sel.*|maxnm.*|minnm.*)(\.f32|\.f64)?$", 1, 1),
    (r"^v(ldr|str)$", 2, 1),
    (r"^v(push|pop|ldm.*|stm.*)$", 5, 5),
    (r"^(ldm.*|stm.*|push|pop)$", 5, 5),
    (r"^(ldrd|strd)$", 3, 2),
    (r"^(ldr|ldrb|ldrh|ldrsb|ldrsh|ldrex.*)$", 2, 1),
    (r"^(str|strb|strh|strex.*)$", 1, 1),
    (r"^(udiv|sdiv)$", 7, 7),
    (r"^(mla|mls|smlal|umlal)$", 2, 1),
    (r"^(b|bl|blx|bx)$", 3, 1),
    (r"^(b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)|cbn?z)$", 2, 1),
    (r"^it[te]*$", 1, 1),
]


def cycles(mnemonic, core):
    """Cycles charged to one execution of mnemonic on core (cortex-m3/m4/m7)."""
    m7 = core == "cortex-m7"
    if "/" in mnemonic:  # load/store multiple with its word count
        return 1 + int(mnemonic.split("/")[1])
    for pattern, m4_cycles, m7_cycles in _TABLE:
        if re.match(pattern, mnemonic):
            value = m7_cycles if m7 else m4_cycles
            return 1 if value is None else value
    return 1  # data processing, moves, multiplies, compares: single cycle


def estimate(histogram, core):
    """Total estimated cycles of a {mnemonic: count} histogram."""
    return sum(count * cycles(name, core) for name, count in histogram.items())
