#!/usr/bin/env python3
"""The generator's layout (generator/README.md), read from its #include lines.

  layers.py GENERATOR_DIR [--max-files N] [--max-chain N]

A unit is a source file with its header (codegen/linalg/lu.h and lu.cpp). Checks
  - no cycle among the units, and none among the folders: every folder
    includes only folders below it;
  - at most --max-files source files (.h and .cpp) in each folder;
  - the longest include chain at most --max-chain units, counting both ends.
Prints the folders bottom up with their floors and the longest chain; exits
1 on a violation.
"""
import argparse
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def read_units(root):
    """{unit: set of units it includes}, units as paths without extension."""
    units = {}
    for folder, _, names in os.walk(root):
        for name in names:
            if not name.endswith((".h", ".cpp")):
                continue
            path = os.path.join(folder, name)
            unit = os.path.splitext(os.path.relpath(path, root))[0]
            with open(path, encoding="utf-8") as f:
                included = INCLUDE.findall(f.read())
            deps = units.setdefault(unit, set())
            for inc in included:
                target = os.path.splitext(inc)[0]
                if os.path.exists(os.path.join(root, inc)) and target != unit:
                    deps.add(target)
    return units


def find_cycle(graph):
    """A cycle of the graph as a list of nodes, or None."""
    state, stack = {}, []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for dep in sorted(graph.get(node, ())):
            if state.get(dep) == 1:
                return stack[stack.index(dep):] + [dep]
            if dep not in state:
                found = visit(dep)
                if found:
                    return found
        state[node] = 2
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def longest_chains(graph):
    """{node: the longest chain of includes from it, itself first} (acyclic graph)."""
    memo = {}

    def chain(node):
        if node not in memo:
            best = []
            for dep in graph.get(node, ()):
                c = chain(dep)
                if len(c) > len(best) or (len(c) == len(best) and c < best):
                    best = c
            memo[node] = [node] + best
        return memo[node]

    for node in graph:
        chain(node)
    return memo


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("generator")
    parser.add_argument("--max-files", type=int, default=10)
    parser.add_argument("--max-chain", type=int, default=10)
    args = parser.parse_args()

    units = read_units(args.generator)
    problems = []
    cycle = find_cycle(units)
    if cycle:
        problems.append("include cycle among units: " + " -> ".join(cycle))
    folders = {}
    for unit, deps in units.items():
        folder = os.path.dirname(unit)
        folders.setdefault(folder, set()).update(os.path.dirname(d) for d in deps if os.path.dirname(d) != folder)
    folder_cycle = find_cycle(folders)
    if folder_cycle:
        problems.append("folders include each other: " + " -> ".join(folder_cycle))
    for folder in sorted(folders):
        count = sum(1 for n in os.listdir(os.path.join(args.generator, folder)) if n.endswith((".h", ".cpp")))
        if count > args.max_files:
            problems.append("%s holds %d source files, above %d" % (folder, count, args.max_files))
    if not cycle and not folder_cycle:
        floors = {f: len(c) for f, c in longest_chains(folders).items()}
        for folder in sorted(folders, key=lambda f: (floors[f], f)):
            print("floor %2d  %s/" % (floors[folder], folder))
        chains = longest_chains(units)
        longest = max(chains.values(), key=len)
        print("longest include chain, %d units: %s" % (len(longest), " -> ".join(longest)))
        if len(longest) > args.max_chain:
            problems.append("the longest include chain has %d units, above %d" % (len(longest), args.max_chain))
    for p in problems:
        print("layers: " + p)
    print("layers: %d units in %d folders, %d problems" % (len(units), len(folders), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
