"""The package's layers (docs/architecture.md), read from the imports with ast: every import of spherio_cli, at
module level or inside a function, goes down the order below, and no set of modules imports itself in a circle.

Top to bottom: the package's facade, cli -> batch (how many events, where they run) -> pipeline (one full event:
the stages in order) -> analysis (observables, plots, validation) -> the physics blocks in the order of the data
(hbt and emission, freezeout, hydro, ic, eos, hadrons) -> output (file formats, which the IC and EOS blocks call to
read and write theirs) -> options (aread) -> the leaves: state, numerics, analytic; errors, units, version. The
examples that ship with the package (spherio_cli/optns/, e.g. a user EOS) stand above it all, like user code.
"""

from __future__ import annotations

import ast
from pathlib import Path

import spherio_cli

PACKAGE = Path(spherio_cli.__file__).parent

RANK = {
    "errors": 0, "units": 0, "version": 0,
    "state": 1, "numerics": 1, "analytic": 1, "progress": 1,
    "options": 2,
    "hadrons": 3,
    "output": 4,
    "eos": 5,
    "ic": 6,
    "hydro": 7,
    "freezeout": 8,
    "emission": 9, "hbt": 9,
    "analysis": 10,
    "plan": 11,
    "pipeline": 12,
    "batch": 13, "api": 13,
    "warmup": 14,
    "cli": 15,
    "": 16, "__main__": 16,
    "optns": 17,  # the example files spherio ships (spherio example): user code, above the package it uses
}
"""The layer of each top-level module or sub-package ("" is spherio_cli/__init__.py): an import must go to a
strictly lower rank, or stay inside its own sub-package."""


def modules() -> dict[str, Path]:
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found[".".join(parts)] = path
    return found


def imports(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The spherio_cli modules ``name`` imports (relative to the package), wherever the import statement is."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)] if node.level > 1 else package
                target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            elif node.module and node.module.split(".")[0] == "spherio_cli":
                target = node.module.partition(".")[2]
            else:
                continue
            names = [f"{target}.{a.name}".strip(".") for a in node.names]
            out.update(n if n in known else target for n in names)
        elif isinstance(node, ast.Import):
            out.update(a.name.partition(".")[2] for a in node.names if a.name.split(".")[0] == "spherio_cli")
    resolved = set()
    for target in out:
        while target not in known and "." in target:
            target = target.rsplit(".", 1)[0]
        if target != name:
            resolved.add(target)
    return resolved


def graph() -> dict[str, set[str]]:
    known = modules()
    return {name: imports(name, path, known) for name, path in known.items()}


def top(name: str) -> str:
    return name.split(".")[0]


def test_every_module_has_a_layer():
    assert {top(m) for m in modules()} <= set(RANK), sorted({top(m) for m in modules()} - set(RANK))


def test_imports_go_down_the_layers():
    upward = sorted(f"{a} -> {b}" for a, targets in graph().items() for b in targets
                    if top(a) != top(b) and RANK[top(b)] >= RANK[top(a)])
    assert not upward, "imports that do not go down the layers:\n" + "\n".join(upward)


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def test_no_module_imports_itself_in_a_circle():
    edges = graph()
    # a package's __init__ that re-exports its modules is not a cycle with them: drop the edges into a package
    # from its own modules
    edges = {a: {b for b in targets if not a.startswith(b + ".")} for a, targets in edges.items()}
    assert cycles(edges) == []


def test_the_checks_can_fail():
    """The checks find an upward edge and a cycle when there is one."""
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert RANK[top("eos.base")] > RANK[top("output.atomic")]  # eos may call output, not the reverse
    fake = {"output.atomic": {"eos.base"}}
    assert [f"{a} -> {b}" for a, bs in fake.items() for b in bs if RANK[top(b)] >= RANK[top(a)]]
