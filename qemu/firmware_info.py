"""What the cross build knows about a firmware: board, sizes and stack."""
import glob
import os
import re
import subprocess


def board(cross_build):
    """{board, machine, core, fpu} written by target/CMakeLists.txt."""
    info = {}
    for line in open(os.path.join(cross_build, "board.txt")):
        key, value = line.split(None, 1)
        info[key] = value.strip()
    return info


def vector(path):
    """The arrays of a test vector header (tests/qemu/make_vectors.c.in)."""
    text = open(path).read()
    arrays = {}
    for name, body in re.findall(r"static const TEST_REAL (\w+)\[\d+\] = \{([^}]*)\}", text):
        arrays[name] = [float(v.rstrip("f")) for v in body.split(",") if v.strip()]
    _, nu, np_ = (int(v) for v in re.search(r"sizes: nx (\d+) nu (\d+) np (\d+)", text).groups())
    arrays["sizes"] = (nu, np_)
    return arrays


def header_macro(path, name):
    """The integer value of `#define NAME value` in a generated header."""
    return int(re.search(r"#define {} (\d+)".format(name), open(path).read()).group(1))


def stack_bound(header, macro_prefix):
    """The documented bound on the worst-case stack of <prefix>integrate
    (docs/TARGETS.md): 1 KiB + 48 * NK * sizeof(real) bytes."""
    real = 4 if re.search(r"typedef float \w+_real;", open(header).read()) else 8
    return 1024 + 48 * header_macro(header, macro_prefix + "NK") * real


def integrator_sizes(cross_build, name):
    """text, data, bss of the generated integrator's object (flash and static RAM)."""
    lib = glob.glob(os.path.join(cross_build, "target", "lib{}.a".format(name)))[0]
    out = subprocess.run(["arm-none-eabi-size", "-t", lib], check=True, capture_output=True, text=True).stdout
    text, data, bss = (int(v) for v in out.splitlines()[-1].split()[:3])
    return text, data, bss


def symbol_size(elf, symbol):
    out = subprocess.run(["arm-none-eabi-nm", "-S", elf], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        f = line.split()
        if len(f) == 4 and f[3] == symbol:
            return int(f[1], 16)
    return 0


def worst_case_stack(cross_build, name, entry):
    """Deepest stack of entry's call tree from GCC's -fcallgraph-info=su
    (.ci files), in bytes, and the external functions it calls (whose own
    stack, in libm, is not included)."""
    nodes, edges = {}, {}
    for ci in glob.glob(os.path.join(cross_build, "target", "CMakeFiles", name + ".dir", "**", "*.ci"),
                        recursive=True):
        text = open(ci).read()
        for title, label in re.findall(r'node: \{ title: "([^"]+)" label: "([^"]+)"', text):
            m = re.search(r"(\d+) bytes", label)
            nodes[title] = int(m.group(1)) if m else None
        for source, target in re.findall(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', text):
            edges.setdefault(source, set()).add(target)
    external = set()

    def depth(node, seen):
        if nodes.get(node) is None:
            external.add(node.split(":")[-1])
            return 0
        return nodes[node] + max([depth(t, seen | {node}) for t in edges.get(node, ()) if t not in seen] + [0])

    return depth(entry, frozenset()), sorted(external)
