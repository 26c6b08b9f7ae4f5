#!/usr/bin/env python3
"""Assemble README.md from docs/*.md (each module's docs are written next to its code's owner).

Order: intro, status, each module, architecture. Headings inside module docs are demoted one
level so the README has one title. Run after editing any docs/*.md: python3 scripts/make_readme.py
"""
import pathlib
import re

root = pathlib.Path(__file__).resolve().parent.parent
docs = root / "docs"
order = ["intro", "status", "io", "transfer", "render", "lens", "mri", "gesture", "viewer", "cuda", "architecture",
         "development"]


def demote(text: str) -> str:
    out, fence = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fence = not fence
        if not fence and re.match(r"^#{1,5} ", line):
            line = "#" + line
        out.append(line)
    return "\n".join(out) + "\n"


parts = []
for name in order:
    p = docs / f"{name}.md"
    if not p.exists():
        continue
    text = p.read_text()
    parts.append(text if name == "intro" else demote(text) if not text.startswith("## ") else text)
readme = "\n".join(parts)
# Images in docs/ are referenced relative to docs/; the README lives one level up.
readme = readme.replace("](images/", "](docs/images/")
(root / "README.md").write_text(readme)
print(f"README.md: {len(readme.splitlines())} lines")
