# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""tools/bootstrap's Python environment: made with Debian's /usr/bin/python3, so
any user of the machine can run it (issue 28 item 7: one made with a python3
under /root, mode 700, gave another user "Permission denied")."""

import os
import stat
import sys
from pathlib import Path

import pytest

from hopperfoam.layout import REPO

VENV = REPO / ".venv"


@pytest.mark.skipif(not (VENV / "pyvenv.cfg").exists(), reason="no .venv (run ./Alltest)")
def test_the_venv_is_debians_python_and_open_to_every_user():
    cfg = dict(line.split(" = ", 1) for line in (VENV / "pyvenv.cfg").read_text().splitlines()
               if " = " in line)
    assert cfg["home"] == "/usr/bin", f".venv made with {cfg['home']}: run tools/bootstrap"
    python = (VENV / "bin" / "python").resolve()
    assert python.parent == Path("/usr/bin")
    for part in [python, *python.parents]:  # every folder on the way is open to others
        mode = part.stat().st_mode
        assert mode & stat.S_IXOTH, f"{part} is closed to other users ({stat.filemode(mode)})"
    if Path(sys.prefix).resolve() == VENV.resolve():  # the suite runs in it
        assert os.access(python, os.X_OK)
