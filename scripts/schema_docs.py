#!/usr/bin/env python3
"""Regenerate the key tables of the docs from the schema: every block between
`<!-- BEGIN biped schema --section S -->` and `<!-- END biped schema --section S -->`
in docs/*.md becomes the output of `biped schema --section S` (the SchemaDoc test
fails until they match).

    scripts/schema_docs.py [--biped build/release/apps/biped/biped] [--check]
"""
import argparse
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"(<!-- BEGIN biped schema --section (\w+) -->\n)(.*?)(<!-- END biped schema --section \2 -->)",
                   re.S)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--biped", default=str(ROOT / "build/release/apps/biped/biped"))
    ap.add_argument("--check", action="store_true", help="only report the blocks that differ (exit 1)")
    o = ap.parse_args()
    stale = []
    for doc in sorted((ROOT / "docs").glob("*.md")):
        text = doc.read_text()

        def table(m):
            out = subprocess.run([o.biped, "schema", "--section", m.group(2)], capture_output=True, text=True,
                                 check=True).stdout
            if out != m.group(3):
                stale.append(f"{doc.relative_to(ROOT)}: --section {m.group(2)}")
            return m.group(1) + out + m.group(4)

        new = BLOCK.sub(table, text)
        if new != text and not o.check:
            doc.write_text(new)
    for s in stale:
        print(("stale: " if o.check else "regenerated: ") + s)
    return 1 if stale and o.check else 0


if __name__ == "__main__":
    sys.exit(main())
