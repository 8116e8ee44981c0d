# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The package's shape: no import cycle between its modules (lazy imports counted)."""

import ast
from pathlib import Path

import pytest

import hopperfoam

PACKAGE = Path(hopperfoam.__file__).parent


def _imports() -> dict[str, set[str]]:
    """Module -> the package modules it imports anywhere in its text."""
    graph = {}
    for path in PACKAGE.glob("*.py"):
        name = path.stem
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    deps.add(node.module.split(".")[0])
                else:
                    deps.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("hopperfoam"):
                part = (node.module or "").removeprefix("hopperfoam").lstrip(".")
                deps.update([part.split(".")[0]] if part else [a.name for a in node.names])
        graph[name] = {d for d in deps if (PACKAGE / f"{d}.py").exists() and d != name}
    return graph


def test_no_import_cycle():
    graph = _imports()
    state: dict[str, int] = {}
    cycles = []

    def visit(node, stack):
        state[node] = 1
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                cycles.append(" -> ".join(stack[stack.index(dep):] + [dep]))
            elif dep not in state:
                visit(dep, stack + [dep])
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert not cycles, "\n".join(cycles)


def test_the_readme_layout_names_every_module():
    readme = (PACKAGE.parents[1] / "README.md").read_text()
    missing = [p.name for p in PACKAGE.glob("*.py") if f"`{p.name}`" not in readme]
    assert not missing, f"README's layout table leaves out {missing}"


def tracked_sources() -> list[Path]:
    """The project's source files: Python, C++ and scripts (a #! first line)."""
    import subprocess

    root = PACKAGE.parents[1]
    names = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True,
                           check=True).stdout.split()
    out = []
    for name in names:
        path = root / name
        if path.suffix in (".py", ".C", ".H") or (path.is_file() and path.read_bytes()[:2] == b"#!"):
            out.append(path)
    return out


def test_every_source_file_is_under_the_licence():
    root = PACKAGE.parents[1]
    assert "GNU GENERAL PUBLIC LICENSE" in (root / "LICENSE").read_text()[:200]
    assert "Version 3" in (root / "LICENSE").read_text()[:300]
    sources = tracked_sources()
    assert len(sources) > 100
    missing = [str(p.relative_to(root)) for p in sources
               if "SPDX-License-Identifier: GPL-3.0-or-later" not in "".join(
                   p.read_text(errors="replace").splitlines(keepends=True)[:3])]
    assert not missing, f"no SPDX line in the first three lines of {missing}"


def test_the_public_api_is_declared_and_typed():
    import hopperfoam

    assert set(hopperfoam.__all__) == set(hopperfoam.API)  # the constants are layout's
    for name in hopperfoam.__all__:
        assert getattr(hopperfoam, name) is not None, name
    from hopperfoam import Job, Scene, compose, run_case  # what the README shows

    assert Scene().geometry.alpha_deg == 90.0 and callable(compose) and callable(run_case)
    assert Job.__module__ == "hopperfoam.pipeline"
    assert (PACKAGE / "py.typed").exists()
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        hopperfoam.nonesuch  # noqa: B018


def test_no_module_imports_a_name_from_the_package_face():
    # issue 43 item 3: six modules imported REPO, CASE_TEMPLATE or MESH_SKELETON from
    # the package's __init__, which names the public API
    import ast

    import hopperfoam

    defined = set(hopperfoam.API) | {"REPO", "CASE_TEMPLATE", "MESH_SKELETON"}
    for path in PACKAGE.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None:
                names = {a.name for a in node.names} & defined
                assert not names, f"{path.name} imports {names} from the package face"
