#!/usr/bin/env python3
"""The layers of lib/ (lib/README.md, "Layers") held against every #include.

A file in folder A of lib/ may include a header of its own folder or of a
folder that A's row below allows; a study never includes another study.
Fails (exit 1) naming file, line and include on an include that runs up a
layer or sideways between studies, on a quoted include that is not written
from lib/'s root, on a source file at lib/'s root, and on a folder of lib/
with sources that the table does not know (a new folder must be placed).

    python3 tests/layout/layers.py [ROOT]     ROOT defaults to the checkout
"""
import pathlib
import re
import sys

BASE = {"arith": set(), "output": {"arith"}, "model": {"arith"}}
BASE["scene"] = {"arith", "model"}
BASE["core"] = {"arith", "model"}
UNDER_STUDIES = {"arith", "output", "model", "scene", "core"}
STUDIES = ["checks", "eval", "audit", "converge", "solve", "golden", "prove"]
ALLOWED = dict(BASE, **{s: UNDER_STUDIES for s in STUDIES})
ALLOWED["python"] = UNDER_STUDIES | set(STUDIES)
# Folders of lib/ that hold no C++ sources.
NOT_CODE = {"cmake"}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def main(root: pathlib.Path) -> int:
    lib = root / "lib"
    problems = []
    for f in sorted(lib.iterdir()):
        if f.is_file() and f.name not in ("README.md", "CMakeLists.txt"):
            problems.append(f"lib/{f.name}: a file at lib/'s root (place it in a layer's folder)")
        if f.is_dir() and f.name not in ALLOWED and f.name not in NOT_CODE:
            problems.append(f"lib/{f.name}/: a folder the layer table of tests/layout/layers.py does not place")
    checked = 0
    for f in sorted(lib.rglob("*.[ch]pp")):
        rel = f.relative_to(lib)
        if len(rel.parts) < 2:
            continue  # reported above
        folder = rel.parts[0]
        for n, line in enumerate(f.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if not (lib / target).is_file():
                problems.append(f"lib/{rel}:{n}: #include \"{target}\" is not a path from lib/'s root")
                continue
            checked += 1
            to = pathlib.PurePosixPath(target).parts[0]
            if to != folder and to not in ALLOWED.get(folder, set()):
                why = "another study" if to in STUDIES and folder in STUDIES else "a layer above it"
                problems.append(f"lib/{rel}:{n}: {folder}/ includes {target}, {why} "
                                f"({folder}/ may include: {', '.join(sorted(ALLOWED.get(folder, ()))) or 'nothing of lib/'})")
    for p in problems:
        print(p, file=sys.stderr)
    if checked == 0:
        print("layers: no include of lib/ found: nothing checked", file=sys.stderr)
        return 1
    print(f"layers: {checked} includes of lib/ checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])))
