# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""layout owns the case folder's names: no other module writes one of them out."""

import ast
from pathlib import Path

from hopperfoam import layout

PACKAGE = Path(layout.__file__).parent


def _names() -> dict[str, str]:
    """Every name layout defines (file, folder, field and function-object names)."""
    out = {}
    for key, value in vars(layout).items():
        if key.isupper() and isinstance(value, str):
            out[value] = key
        elif key.isupper() and isinstance(value, tuple):
            out.update({v: key for v in value if isinstance(v, str)})
    return out


def _string_constants(tree: ast.AST) -> list[ast.Constant]:
    """The str constants of a module that are not docstrings."""
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                docstrings.add(id(first.value))
    for node in ast.walk(tree):  # attribute docstrings: a bare string after an assignment
        for body in (getattr(node, "body", None), getattr(node, "orelse", None)):
            for stmt in body if isinstance(body, list) else ():
                if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
                    docstrings.add(id(stmt.value))
    return [n for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str) and id(n) not in docstrings]


OTHER_MEANINGS = {"corrupt", "slurm"}
"""Words of a layout name that mean something else elsewhere: faults.KINDS' 'corrupt'
is a kind of failure, not the corrupt/ folder; --scheduler slurm names the scheduler,
not the slurm/ folder."""


def test_no_module_but_layout_writes_a_case_name():
    names = {v: k for v, k in _names().items() if v not in OTHER_MEANINGS}
    assert {"results.json", "solidsOutlet", "0.orig", "alpha.particles"} <= set(names)
    found = []
    for path in sorted(PACKAGE.glob("*.py")):
        if path.name == "layout.py":
            continue
        for node in _string_constants(ast.parse(path.read_text())):
            if node.value in names:
                found.append(f"{path.name}:{node.lineno}: {node.value!r} (layout.{names[node.value]})")
    assert not found, "\n".join(found)


def test_layout_imports_nothing_of_the_package():
    """Every module may read its names: layout depends on nothing."""
    tree = ast.parse(Path(layout.__file__).read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level > 0]
