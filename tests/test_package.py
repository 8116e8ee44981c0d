"""The package's shape: no import cycle between its modules (lazy imports counted)."""

import ast
from pathlib import Path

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


def test_the_readme_is_short_and_its_layout_names_every_module():
    readme = (PACKAGE.parents[1] / "README.md").read_text()
    assert len(readme.splitlines()) < 300
    missing = [p.name for p in PACKAGE.glob("*.py") if f"`{p.name}`" not in readme]
    assert not missing, f"README's layout table leaves out {missing}"
