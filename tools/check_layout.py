#!/usr/bin/env python3
"""Checks that every module includes only the modules it may use.

The allowed edges are the module graph of docs/ARCHITECTURE.md (and of the
DEPS of each meshwave_module in CMakeLists.txt): a module may include itself,
the modules listed for it, and what those may include in turn. Any other
`#include "host/<module>/..."` or `#include "gltf_io/..."` is reported with its
file and line, and the exit status is 1.

usage: tools/check_layout.py [REPO_ROOT]
"""
import pathlib
import re
import sys

# module -> the modules it uses directly. "io" is gltf_io/, "cli" is tools/
# (without tools/bench/), "bench" is tools/bench/.
ALLOWED = {
    "common": [],
    "gpu": ["common"],
    "plot": ["common"],
    "mesh": ["common"],
    "io": ["mesh"],
    "generate": ["mesh"],
    "param": ["mesh", "plot"],
    "proxy": ["param"],
    "sampling": ["mesh", "gpu", "plot"],
    "wavelet": ["gpu", "plot"],
    "synth": ["gpu"],
    "fourier": ["wavelet", "synth"],
    "render": ["mesh", "io", "gpu", "plot"],
    "pipeline": ["io", "fourier", "synth", "proxy", "sampling", "wavelet", "generate"],
    "api": ["pipeline"],
    "cli": ["pipeline", "render", "bench"],
    "bench": ["cli"],
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"(host/([a-z_]+)/|gltf_io/|tools/bench/|tools/)')


def closure(module, seen=None):
    seen = set() if seen is None else seen
    for dep in ALLOWED[module]:
        if dep not in seen:
            seen.add(dep)
            closure(dep, seen)
    return seen


def module_of(path, root):
    rel = path.relative_to(root).parts
    if rel[0] == "host" and len(rel) > 2:
        return rel[1]
    if rel[0] == "gltf_io":
        return "io"
    if rel[0] == "tools":
        return "bench" if len(rel) > 2 and rel[1] == "bench" else "cli"
    return None


def included_module(match):
    prefix = match.group(1)
    if prefix.startswith("host/"):
        return match.group(2)
    if prefix == "gltf_io/":
        return "io"
    return "bench" if prefix == "tools/bench/" else "cli"


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent).resolve()
    problems = []
    files = [p for d in ("host", "gltf_io", "tools") for p in (root / d).rglob("*") if p.suffix in (".h", ".cpp")]
    for path in sorted(files):
        module = module_of(path, root)
        if module is None:
            continue
        if module not in ALLOWED:
            problems.append(f"{path.relative_to(root)}: module '{module}' is not in the layout (tools/check_layout.py)")
            continue
        allowed = closure(module) | {module}
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            match = INCLUDE.match(line)
            if match and included_module(match) not in allowed:
                problems.append(f"{path.relative_to(root)}:{number}: module '{module}' may not include "
                                f"'{included_module(match)}' ({line.strip()})")
    for problem in problems:
        print(problem)
    if problems:
        print(f"{len(problems)} include(s) break the layout of docs/ARCHITECTURE.md")
        return 1
    print(f"layout ok: {len(files)} files, every include within its module's dependencies")
    return 0


if __name__ == "__main__":
    sys.exit(main())
