"""seawall.scene reads one module at a time: its modules import one another in one direction,
geometry.py needs none of them, and the package exports the names the other stages use."""

from __future__ import annotations

import ast
from pathlib import Path

import seawall.scene

PACKAGE = Path(seawall.scene.__file__).parent


def runtime_scene_imports(path: Path, modules: set[str]) -> set[str]:
    """The `modules` a file imports when it runs (not under `if TYPE_CHECKING`)."""
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            return
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == "seawall.scene":
                found.update(f"seawall.scene.{a.name}" for a in node.names)
            else:
                found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    return found & modules


def import_graph(package: Path = PACKAGE) -> dict[str, set[str]]:
    """seawall.scene.X -> the seawall.scene modules X imports at run time."""
    files = [p for p in package.glob("*.py") if p.stem != "__init__"]
    modules = {f"seawall.scene.{p.stem}" for p in files}
    return {f"seawall.scene.{p.stem}": runtime_scene_imports(p, modules) for p in files}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of the graph as [a, b, ..., a], or None."""
    done: set[str] = set()

    def walk(module: str, path: list[str]) -> list[str] | None:
        if module in path:
            return path[path.index(module):] + [module]
        if module in done:
            return None
        for dep in sorted(graph.get(module, ())):
            if cycle := walk(dep, path + [module]):
                return cycle
        done.add(module)
        return None

    return next((c for m in sorted(graph) if (c := walk(m, []))), None)


def test_scene_modules_import_each_other_without_a_cycle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_geometry_needs_no_other_scene_module():
    assert import_graph()["seawall.scene.geometry"] == set()


def test_the_cycle_check_sees_a_cycle(tmp_path):
    """The check fails on a cycle (so a passing run means there is none); an import under
    TYPE_CHECKING does not count."""
    (tmp_path / "a.py").write_text("from seawall.scene.b import x\n")
    (tmp_path / "b.py").write_text("if TYPE_CHECKING:\n    from seawall.scene.c import y\n"
                                   "from seawall.scene import a\n")
    (tmp_path / "c.py").write_text("import numpy\n")
    graph = import_graph(tmp_path)
    assert graph == {"seawall.scene.a": {"seawall.scene.b"}, "seawall.scene.b": {"seawall.scene.a"},
                     "seawall.scene.c": set()}
    assert find_cycle(graph) == ["seawall.scene.a", "seawall.scene.b", "seawall.scene.a"]


def test_no_module_over_500_lines_and_no_function_over_80():
    for path in PACKAGE.glob("*.py"):
        text = path.read_text()
        assert text.count("\n") <= 500, path.name
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                assert length <= 80, f"{path.name}: {node.name} has {length} lines"


def test_public_names_stay_importable_from_seawall_scene():
    from seawall.scene import (MACH_MAX, TAIT_GAMMA, Fluid, Geometry, Guard, Output,  # noqa: F401
                               PaddleLaw, Problem, Resolution, Run, Scene, SceneError, Time,
                               Walls, derived, geometry, load_scene, paddle_motion,
                               scene_from_dict, with_overrides)

    assert callable(derived) and callable(paddle_motion)  # the functions, not modules
    assert set(seawall.scene.__all__) >= {"Scene", "SceneError", "load_scene", "derived",
                                          "paddle_motion", "scene_from_dict", "with_overrides"}
