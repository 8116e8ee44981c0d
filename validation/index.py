# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/INDEX.md from validation/manifest.toml: what each result here answers,
whether it is current or superseded (and by what), the command that makes it.

The manifest is the one list: every file in validation/ belongs to one study
(its ``files`` globs); the drivers (``*.py``) and this folder's own documents
are code and prose, not results.  ``--check`` exits 1 naming a file in no study,
a glob that matches nothing, a superseded study without its successor, or an
INDEX.md that is not the manifest's.

    .venv/bin/python validation/index.py [--check]
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
MANIFEST = HERE / "manifest.toml"
INDEX = HERE / "INDEX.md"
NOT_RESULTS = ("*.py", "README.md", "INDEX.md", "manifest.toml")
STATUSES = ("current", "superseded")


@dataclass
class Study:
    files: list[str]
    question: str
    status: str
    command: str
    superseded_by: str = ""


def load(path: Path = MANIFEST) -> list[Study]:
    studies = [Study(**entry) for entry in tomllib.loads(path.read_text())["study"]]
    for s in studies:
        if s.status not in STATUSES:
            raise ValueError(f"{path}: status {s.status!r} of {s.files[0]}: one of {STATUSES}")
    return studies


def results(folder: Path = HERE) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.is_file()
                  and not any(fnmatch.fnmatch(p.name, g) for g in NOT_RESULTS))


def problems(studies: list[Study], names: list[str]) -> list[str]:
    """What is wrong between the manifest and the folder (empty: nothing)."""
    out = []
    for name in names:
        owners = [s for s in studies if any(fnmatch.fnmatch(name, g) for g in s.files)]
        if not owners:
            out.append(f"{name}: in no study of manifest.toml")
    for s in studies:
        out += [f"{g}: matches no file ({s.question[:40]}...)" for g in s.files
                if not any(fnmatch.fnmatch(n, g) for n in names)]
        if s.status == "superseded" and not s.superseded_by:
            out.append(f"{s.files[0]}: superseded, but by what (superseded_by) is not said")
    return out


def render(studies: list[Study]) -> str:
    lines = ["# validation/: the index", "",
             "Written by `.venv/bin/python validation/index.py` from `manifest.toml` (edit that, "
             "not this).  The measurements and their discussion are in [README.md](README.md).", ""]
    for status, title in (("current", "Current results"), ("superseded", "Superseded (history)")):
        chosen = [s for s in studies if s.status == status]
        lines += [f"## {title} ({len(chosen)})", ""]
        extra = " | superseded by" if status == "superseded" else ""
        lines += [f"| files | question | made by{extra} |",
                  "|---|---|---|" + ("---|" if extra else "")]
        for s in chosen:
            cells = [", ".join(f"`{g}`" for g in s.files), s.question, s.command]
            if extra:
                cells.append(s.superseded_by)
            lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="check only; exit 1 on a problem")
    args = ap.parse_args()
    studies = load()
    found = problems(studies, results())
    text = render(studies)
    if args.check:
        if INDEX.exists() and INDEX.read_text() != text:
            found.append("INDEX.md is not the manifest's: run validation/index.py")
        for p in found:
            print(p, file=sys.stderr)
        return 1 if found else 0
    INDEX.write_text(text)
    for p in found:
        print(p, file=sys.stderr)
    print(f"wrote {INDEX} ({len(studies)} studies)")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
