#!/usr/bin/python3
"""README.md, docs/*.md and the configs' notes cite sources and never point outside the repository.

Usage: /usr/bin/python3 tests/python/test_doc_paths.py SOURCE_DIR
Every backticked or linked path that is absolute (other than system programs such as /usr/bin/python3) or
that leads out of the repository from the file's folder is an error; the seed paper is cited by its title.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1]).resolve()
# Paths of a machine's file system start with one of these (HDF5 object paths such as /results/status do not);
# system programs (/usr/bin/python3) are fine.
MACHINE = {"work", "home", "root", "opt", "mnt", "srv", "var", "etc", "data", "scratch", "shared", "tmp", "media"}
CITATION = 'Seto, Watt and Hopkin, "A Fully Interactive Dynamic Simulation of a Semi-Submersible Towing a Large'
files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), *sorted((ROOT / "configs").rglob("*.md"))]
problems = []
for f in files:
    text = f.read_text()
    refs = re.findall(r"`([^`\s]+)`", text) + re.findall(r"\]\(([^)\s]+)\)", text)
    for ref in refs:
        if "://" in ref:
            continue
        if ref.startswith("/") and ref.strip("/").split("/")[0] in MACHINE:
            problems.append(f"{f.relative_to(ROOT)}: absolute path {ref}")
        elif ref.startswith("../") and ROOT not in (f.parent / ref).resolve().parents:
            problems.append(f"{f.relative_to(ROOT)}: {ref} leads out of the repository")
    if "seed paper" in text or "SIMRMS" in text:
        if CITATION not in " ".join(text.split()):
            problems.append(f"{f.relative_to(ROOT)}: names the paper without its citation")
if problems:
    sys.exit("\n".join(problems))
print(f"ok: {len(files)} files")
