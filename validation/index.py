# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/INDEX.md from validation/manifest.toml: what each result here answers,
whether it is current or superseded (and by what), the command that makes it.

The manifest is the one list: every file in validation/'s question folders
(build/, prediction/, convergence/, model/, cost/, stability/; superseded ones in
archive/) belongs to one study (its ``files`` globs, relative to validation/);
the drivers (``*.py`` at the top) and the READMEs are code and prose, not
results.  ``--check`` exits 1 naming a file in no study, a glob that matches
nothing, a study whose files span folders, a current study in archive/ or a
superseded one outside it, a superseded study without its successor or the
commit it describes, or an INDEX.md that is not the manifest's.

    .venv/bin/python validation/index.py [--check]
"""

from __future__ import annotations

import argparse
import fnmatch
import re
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
MANIFEST = HERE / "manifest.toml"
INDEX = HERE / "INDEX.md"
NOT_RESULTS = ("*.py", "README.md", "*/README.md", "INDEX.md", "manifest.toml")
ARCHIVE = "archive"
FOLDER_ORDER = ("prediction", "convergence", "model", "cost", "stability", "build", ARCHIVE)
"""The question folders, in the order INDEX.md lists them."""
STATUSES = ("current", "superseded")


@dataclass
class Study:
    files: list[str]
    question: str
    status: str
    command: str
    superseded_by: str = ""
    commit: str = ""
    """For a superseded study: the commit whose code its results describe (the last
    that wrote them)."""

    @property
    def folder(self) -> str:
        return self.files[0].split("/")[0] if "/" in self.files[0] else ""


def load(path: Path = MANIFEST) -> list[Study]:
    studies = [Study(**entry) for entry in tomllib.loads(path.read_text())["study"]]
    for s in studies:
        if s.status not in STATUSES:
            raise ValueError(f"{path}: status {s.status!r} of {s.files[0]}: one of {STATUSES}")
    return studies


def results(folder: Path = HERE) -> list[str]:
    """Every result file below ``folder``, relative to it (``convergence/x.csv``)."""
    names = (p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()
             and "__pycache__" not in p.parts)
    return sorted(n for n in names if not any(fnmatch.fnmatch(n, g) for g in NOT_RESULTS))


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
        if s.status == "superseded" and not s.commit:
            out.append(f"{s.files[0]}: superseded, but the commit it describes is not said")
        if len({g.split("/")[0] if "/" in g else "" for g in s.files}) != 1 or not s.folder:
            out.append(f"{s.files[0]}: a study's files lie in one question folder")
        elif (s.folder == ARCHIVE) != (s.status == "superseded"):
            out.append(f"{s.files[0]}: a {s.status} study "
                       + ("in archive/" if s.folder == ARCHIVE else "outside archive/"))
    return out


LINK = re.compile(r"\]\(([^)\s]+)\)")


def anchors(md: Path) -> set[str]:
    """The section anchors of a Markdown file, as GitHub writes them."""
    out = set()
    for line in md.read_text().splitlines():
        if line.startswith("#"):
            h = re.sub(r"[^\w\- ]", "", line.lstrip("#").strip().lower())
            out.add(h.replace(" ", "-"))
    return out


def broken_links(mds: list[Path]) -> list[str]:
    """Relative links of these Markdown files whose file, or section, is not there."""
    out = []
    for md in mds:
        for target in LINK.findall(md.read_text()):
            if re.match(r"^[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            dest = (md.parent / path).resolve() if path else md
            if not dest.exists():
                out.append(f"{md.relative_to(REPO)}: link to {target}: no such file")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                out.append(f"{md.relative_to(REPO)}: link to {target}: no such section")
    return out


def documents() -> list[Path]:
    """The Markdown a newcomer follows: the top README and everything in validation/."""
    return [REPO / "README.md", *sorted(HERE.rglob("*.md"))]


def render(studies: list[Study]) -> str:
    lines = ["# validation/: the index", "",
             "Written by `.venv/bin/python validation/index.py` from `manifest.toml` (edit that, "
             "not this).  The measurements and their discussion are in [README.md](README.md).", ""]
    for status, title in (("current", "Current results"), ("superseded", "Superseded (history)")):
        chosen = [s for s in studies if s.status == status]
        lines += [f"## {title} ({len(chosen)})", ""]
        extra = " | superseded by | describes commit" if status == "superseded" else ""
        lines += [f"| folder | files | question | made by{extra} |",
                  "|---|---|---|---|" + ("---|---|" if extra else "")]
        for s in sorted(chosen, key=lambda s: FOLDER_ORDER.index(s.folder)
                        if s.folder in FOLDER_ORDER else len(FOLDER_ORDER)):
            cells = [f"[{s.folder}/]({s.folder}/README.md)",
                     ", ".join(f"`{g.split('/', 1)[1]}`" for g in s.files), s.question, s.command]
            if extra:
                cells += [s.superseded_by, f"`{s.commit}`"]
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
    found += broken_links(documents())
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
