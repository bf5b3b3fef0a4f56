#!/usr/bin/env python3
"""The README's tutorial gives the results it shows (tests/README.md).

Writes the tutorial's scene (its ```toml block) to a scratch directory as
first.toml, runs every ```sh command of the tutorial there (build/bin/enrich
replaced by $ENRICH, /tmp/ by the scratch directory), and checks that every line
of the output block shown after it appears in what the command prints; lines
with "…" are elisions and skipped. Exit 1 naming the first line that differs.
build/bin/enrich-python is taken from $ENRICH's directory.
Usage: ENRICH=build/bin/enrich python3 tests/tutorial/check_readme.py README.md
"""
import os
import re
import subprocess
import sys
import tempfile


def blocks(text):
    """(language, body) of every fenced block, in order."""
    return [(m.group(1), m.group(2)) for m in re.finditer(r"^```(\w*)\n(.*?)^```$", text, re.S | re.M)]


def main():
    readme = open(sys.argv[1], encoding="utf-8").read()
    tutorial = readme[readme.index("## Ten minutes with enrich"):readme.index("## Layout")]
    enrich = os.environ.get("ENRICH", "build/bin/enrich")
    found = blocks(tutorial)
    scenes = [body for lang, body in found if lang == "toml"]
    if len(scenes) != 1:
        sys.exit("check_readme: expected one toml block in the tutorial, found %d" % len(scenes))
    checked = 0
    with tempfile.TemporaryDirectory() as scratch:
        with open(os.path.join(scratch, "first.toml"), "w", encoding="utf-8") as f:
            f.write(scenes[0])
        for i, (lang, body) in enumerate(found):
            if lang != "sh":
                continue
            # /tmp/ first: the binary's own path may lie under /tmp (a clone there).
            command = body.strip().replace("/tmp/", scratch + "/")
            # The Python wrapper lies beside the tool (build/bin/enrich-python): as written, whatever
            # python3 comes first on PATH (ctest puts one without numpy there).
            command = command.replace("build/bin/enrich-python", os.path.join(os.path.dirname(enrich), "enrich-python"))
            command = re.sub(r"build/bin/enrich(?![-\w])", enrich, command)
            run = subprocess.run(command, shell=True, capture_output=True, text=True)
            printed = (run.stdout + run.stderr).replace(scratch + "/", "/tmp/").splitlines()
            if i + 1 >= len(found) or found[i + 1][0] != "":
                continue  # a command without an output block after it
            for line in found[i + 1][1].splitlines():
                if "…" in line or not line.strip():
                    continue
                if line.rstrip() not in (p.rstrip() for p in printed):
                    print("check_readme: `%s` no longer prints\n  %s" % (body.strip(), line), file=sys.stderr)
                    return 1
                checked += 1
    if checked < 20:
        sys.exit("check_readme: only %d output lines checked: the tutorial lost its examples" % checked)
    print("check_readme: %d lines of the tutorial's output are what the commands print" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
