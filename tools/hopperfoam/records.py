# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Reading the JSON and TOML records a case folder or the project keeps
(scene.json, run.json, results.json, verdict.json, mesh.json, calibration
TOML): a damaged file is named with the fix, never a traceback; and writing
them, the tables (CSV) and figures (PNG) beside them."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path


class CorruptRecord(ValueError):
    """A record file exists but cannot be read."""


def read_json(path: Path, fix: str = "delete it and run the case again") -> dict:
    """The object in ``path``; CorruptRecord naming the file if it is not one."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise CorruptRecord(f"{path}: not valid JSON ({err}): {fix}") from None
    except UnicodeDecodeError:
        raise CorruptRecord(f"{path}: not a text file: {fix}") from None
    except IsADirectoryError:
        raise CorruptRecord(f"{path}: a directory, where a JSON file belongs: {fix}") from None
    if not isinstance(data, dict):
        raise CorruptRecord(f"{path}: expected a JSON object, found {type(data).__name__}: {fix}")
    return data


def read_toml(path: Path, what: str) -> dict:
    """The tables of the TOML file ``path`` (``what`` names it in the message)."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise CorruptRecord(f"{what} {path}: not valid TOML ({err})") from None
    except IsADirectoryError:
        raise CorruptRecord(f"{what} {path}: a directory, not a TOML file") from None
    except UnicodeDecodeError:
        raise CorruptRecord(f"{what} {path}: not a text file") from None


def strict(value):
    """``value`` with every NaN or infinity (nested in dicts and lists) as None:
    JSON has no NaN, and strict parsers refuse Python's bare NaN."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    return value


def write_json(path: Path, data: dict) -> None:
    """Strict JSON (no NaN), written to a temporary file and renamed: a reader
    never sees half a record."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(strict(data), indent=2, allow_nan=False) + "\n")
    tmp.replace(path)


def write_csv(rows: list[dict], path: Path, fields: list[str]) -> None:
    """Rows as CSV with the columns ``fields`` (other keys left out), floats with 6
    significant digits."""
    import csv

    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def md_number(v, spec: str) -> str:
    """A table cell of a study's Markdown: ``v`` formatted by ``spec``, or '-' where it
    is missing (None) or NaN."""
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def code_commit() -> str:
    """The project's git commit (short), or "unknown" outside a checkout: which code
    made a result."""
    import subprocess

    from .layout import REPO

    try:
        return subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def save_figure(fig, path: Path) -> None:
    """A figure as PNG beside its table (120 dpi, tight), and its memory freed."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
