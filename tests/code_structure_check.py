#!/usr/bin/python3
"""Structure checks of the source tree, run by CTest.

--layers: every file under include/radarcal/<layer>/ and src/<layer>/ includes
  only its own layer and the layers it may depend on (README, "Architecture"),
  and no two modules include each other, directly or through others (a module
  is a header with its source: include/radarcal/x/y.h + src/x/y.cc).
--function_length N: no function in src/ is longer than N lines, but for the
  ones that read as the paper's own steps (ALLOWED_LONG) and those named by
  --allow_long NAME (repeatable: a known finding whose fix is under way).
"""
import argparse
import os
import re
import sys

# What each layer may include besides itself.
ALLOWED = {
    "core": set(),
    "io": {"core"},
    "sim": {"core", "io"},
    "estimators": {"core"},
    "study": {"core", "io", "sim", "estimators"},
    "plan": {"core", "io", "sim", "estimators"},
}
# Functions that read as the paper's own steps, and data tables (Make*Table).
ALLOWED_LONG = {"CalibrateEpochAverage"}
INCLUDE = re.compile(r'^\s*#include\s+"radarcal/(\w+)/(\w+)\.h"', re.M)


def sources(root):
    for base, layer_dir in (("include/radarcal", ""), ("src", "")):
        top = os.path.join(root, base)
        for layer in sorted(os.listdir(top)):
            folder = os.path.join(top, layer)
            if not os.path.isdir(folder) or layer not in ALLOWED:
                continue
            for name in sorted(os.listdir(folder)):
                if name.endswith((".h", ".cc")):
                    yield layer, os.path.splitext(name)[0], os.path.join(
                        folder, name)


def check_layers(root):
    problems = []
    graph = {}
    for layer, module, path in sources(root):
        text = open(path, encoding="utf-8").read()
        node = (layer, module)
        graph.setdefault(node, set())
        for used_layer, used_module in INCLUDE.findall(text):
            if used_layer != layer and used_layer not in ALLOWED[layer]:
                problems.append(
                    f"{os.path.relpath(path, root)}: layer {layer} includes "
                    f"radarcal/{used_layer}/{used_module}.h")
            if (used_layer, used_module) != node:
                graph[node].add((used_layer, used_module))
    # A cycle among modules: depth-first search with colours.
    colour = {}

    def visit(node, stack):
        colour[node] = "grey"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if colour.get(nxt) == "grey":
                cycle = stack[stack.index(nxt):] + [nxt]
                problems.append("include cycle: " + " -> ".join(
                    f"{l}/{m}" for l, m in cycle))
            elif nxt not in colour:
                visit(nxt, stack)
        stack.pop()
        colour[node] = "black"

    for node in sorted(graph):
        if node not in colour:
            visit(node, [])
    return problems


def strip(line):
    """The line without string literals, character literals and comments."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//")[0]


def check_function_length(root, limit, allowed=()):
    problems = []
    starts = re.compile(r"^[A-Za-z_]")
    not_functions = ("namespace", "using", "class ", "struct ", "enum ",
                     "template", "static_assert", "extern")
    for layer, module, path in sources(root):
        if not path.endswith(".cc"):
            continue
        lines = open(path, encoding="utf-8").read().split("\n")
        i = 0
        while i < len(lines):
            line = lines[i]
            if not starts.match(line) or line.startswith(not_functions):
                i += 1
                continue
            # Find the body: the first "{" before a ";" at depth 0.
            depth, opened, k = 0, False, i
            while k < len(lines):
                code = strip(lines[k])
                if not opened and ";" in code and "{" not in code:
                    break
                depth += code.count("{") - code.count("}")
                opened = opened or "{" in code
                if opened and depth == 0:
                    break
                k += 1
            if opened:
                length = k - i + 1
                name = re.search(r"([A-Za-z_][\w:]*)\s*\(", line)
                name = name.group(1).split("::")[-1] if name else line
                exempt = name in ALLOWED_LONG or name in allowed or (
                    name.startswith("Make") and name.endswith("Table"))
                if length > limit and not exempt:
                    problems.append(
                        f"{os.path.relpath(path, root)}:{i + 1}: "
                        f"{name} has {length} lines (limit {limit})")
            i = k + 1
    return problems


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("root")
    parser.add_argument("--layers", action="store_true")
    parser.add_argument("--function_length", type=int, default=0)
    parser.add_argument("--allow_long", action="append", default=[],
                        metavar="NAME",
                        help="a function exempt from --function_length")
    args = parser.parse_args()
    problems = []
    if args.layers:
        problems += check_layers(args.root)
    if args.function_length:
        problems += check_function_length(args.root, args.function_length,
                                          args.allow_long)
    for p in problems:
        print(p)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
