"""The package's import graph: no circles.

Read from the source (``ast``): every ``import`` of a ``stickslip`` module, at module level and
inside functions (a deferred import still ties the two modules together). Edges into the package's
facade (``stickslip/__init__.py``, which re-exports the API) are left out.
"""

from __future__ import annotations

import ast
import functools
import os
import subprocess
import sys

import pytest

from conftest import ROOT

SRC = ROOT / "src"
#: the circle left, a deferred import: the wave solver's run behind ``simulate``'s dispatch (the
#: points runners import the sweep's outputs from the leaf ``sweep.outputs``, not the runner)
KNOWN = {
    frozenset({"stickslip.models.waves_run", "stickslip.simulate"}),
}


def _modules():
    out = {}
    for f in (SRC / "stickslip").rglob("*.py"):
        if "_generated" in f.parts:
            continue
        parts = list(f.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


@functools.lru_cache(maxsize=None)
def import_graph(module_level_only=False):
    """``{module: {modules it imports}}`` within the package."""
    mods = _modules()

    def resolve(name):
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    graph = {}
    for name, f in mods.items():
        tree = ast.parse(f.read_text())
        base = name.split(".") if f.name == "__init__.py" else name.split(".")[:-1]
        nodes = tree.body if module_level_only else ast.walk(tree)
        out = set()
        for n in nodes:
            if isinstance(n, ast.Import):
                out |= {resolve(a.name) for a in n.names if a.name.startswith("stickslip")}
            elif isinstance(n, ast.ImportFrom):
                mod = ".".join(base[:len(base) - n.level + 1] + [n.module or ""]).rstrip(".") if n.level else n.module
                if (mod or "").startswith("stickslip"):
                    out |= {resolve(f"{mod}.{a.name}") if f"{mod}.{a.name}" in mods else resolve(mod) for a in n.names}
        graph[name] = out - {None, name, "stickslip"}
    return graph


def circles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(frozenset(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_the_checker_finds_a_circle():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_no_circle_at_module_level():
    assert circles(import_graph(module_level_only=True)) == []


def test_no_new_circle_with_deferred_imports():
    found = set(circles(import_graph()))
    assert found <= KNOWN, found - KNOWN


def test_the_reviewed_circles_are_gone():
    g = import_graph()
    assert "stickslip.params" not in g["stickslip._kernel.friction"]
    assert "stickslip.system" not in g["stickslip.params"]
    assert "stickslip.experiment.oefit" not in g["stickslip.experiment.uncertainty"]
    assert not {m for m in g["stickslip.models.normal_force"] if m.startswith("stickslip.experiment")}


@pytest.mark.parametrize("module", ["stickslip._kernel.friction", "stickslip.experiment.uncertainty",
                                    "stickslip.models.normal_force"])
def test_imports_first_in_a_fresh_interpreter(module):
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    r = subprocess.run([sys.executable, "-c", f"import {module}"], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
