#!/usr/bin/python3
"""Writes the README's runnable examples into a folder, so tests run exactly
what the README shows. An example is the code fence right after a line
`<!-- example: RELATIVE/PATH -->`; it is written to FOLDER/RELATIVE/PATH.

usage: readme_examples.py README.md FOLDER [NAME...]   (default: all)
"""
import os
import re
import sys

MARK = re.compile(r"^<!-- example: (\S+) -->\s*$")


def examples(text):
    lines = text.splitlines()
    found = {}
    for i, line in enumerate(lines):
        match = MARK.match(line)
        if not match:
            continue
        if i + 1 >= len(lines) or not lines[i + 1].startswith("```"):
            raise SystemExit(f"README.md:{i + 2}: no code fence after the "
                             f"example mark {match.group(1)}")
        body = []
        for j in range(i + 2, len(lines)):
            if lines[j].startswith("```"):
                break
            body.append(lines[j])
        else:
            raise SystemExit(f"README.md:{i + 2}: unterminated code fence")
        found[match.group(1)] = "\n".join(body) + "\n"
    return found


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    found = examples(open(sys.argv[1], encoding="utf-8").read())
    wanted = sys.argv[3:] or sorted(found)
    for name in wanted:
        if name not in found:
            raise SystemExit(f"README.md: no example '{name}'")
        path = os.path.join(sys.argv[2], name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as out:
            out.write(found[name])


if __name__ == "__main__":
    main()
