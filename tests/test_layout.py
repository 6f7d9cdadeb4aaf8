"""The architecture's rules for the code itself (docs of architecture.md, Version 3), held:
no module over 600 lines, no class over 300 (the grammar's Transformer excepted), at most 12
modules in a folder, no module importing another's private names, no import circle among the
modules' top-level imports, and every import inside a function deferring a heavy dependency
with its reason."""

from __future__ import annotations

import ast
import collections
from pathlib import Path

from conftest import ROOT

PACKAGES = {"api": "polesynth", "compiler": "polesynth.compiler", "runtime": "polesynth.runtime"}
FILES = sorted(p for top in PACKAGES for p in (ROOT / top).rglob("*.py"))
TRANSFORMER = "compiler/front/parser.py:_ToAst"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    head = PACKAGES[parts[0]]
    if parts[:2] == ["api", "cli"]:
        head, parts = "polesynth.cli", parts[1:]
    name = ".".join([head] + parts[1:])
    return name.removesuffix(".__init__")


TREES = {path: ast.parse(path.read_text()) for path in FILES}
NAMES = {module_name(path): path for path in FILES}


def imported(path: Path, node: ast.ImportFrom) -> str:
    """The module an `from X import ...` names, absolute."""
    if not node.level:
        return node.module or ""
    base = module_name(path).split(".")
    if path.name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def test_no_module_is_longer_than_600_lines():
    long = [(str(p.relative_to(ROOT)), n) for p in FILES
            if (n := len(p.read_text().splitlines())) > 600]
    assert not long


def test_no_class_is_longer_than_300_lines():
    long = []
    for path, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > 300:
                where = f"{path.relative_to(ROOT)}:{node.name}"
                if where != TRANSFORMER:
                    long.append(where)
    assert not long


def test_a_folder_holds_at_most_12_modules():
    counts = collections.Counter(p.parent for p in FILES)
    assert not [str(folder.relative_to(ROOT)) for folder, n in counts.items() if n > 12]


def test_no_module_imports_another_modules_private_names():
    private = [f"{path.relative_to(ROOT)}: {imported(path, node)}.{alias.name}"
               for path, tree in TREES.items() for node in ast.walk(tree)
               if isinstance(node, ast.ImportFrom) for alias in node.names
               if alias.name.startswith("_") and not alias.name.startswith("__")]
    assert not private


def test_the_top_level_imports_have_no_circle():
    graph = collections.defaultdict(set)
    for path, tree in TREES.items():
        me = module_name(path)
        for node in tree.body:
            if isinstance(node, ast.ImportFrom):
                target = imported(path, node)
                for alias in node.names:
                    full = f"{target}.{alias.name}"
                    dest = full if full in NAMES else target
                    # a package's __init__ and its own modules are one unit
                    if dest in NAMES and dest != me and not dest.startswith(me + ".") \
                            and not me.startswith(dest + "."):
                        graph[me].add(dest)
    state: dict[str, int] = {}
    circles = []

    def visit(name, stack):
        state[name] = 1
        for nxt in sorted(graph[name]):
            if state.get(nxt) == 1:
                circles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[name] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not circles


def test_an_import_inside_a_function_defers_a_heavy_dependency_and_says_why():
    lines = {path: path.read_text().splitlines() for path in FILES}
    silent = []
    for path, tree in TREES.items():
        for fn in ast.walk(tree):
            if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            docstring = ast.get_docstring(fn) or ""
            for node in ast.walk(fn):
                if not isinstance(node, (ast.Import, ast.ImportFrom)):
                    continue
                here = lines[path][node.lineno - 1]
                before = lines[path][node.lineno - 2].strip()
                above = lines[path][node.lineno - 3].strip() if node.lineno > 2 else ""
                if "#" in here or before.startswith("#") or above.startswith("#") or \
                        "import" in docstring or "deferred" in docstring.lower():
                    continue
                if isinstance(node, ast.ImportFrom) and any(
                        "#" in lines[path][k - 1] for k in range(node.lineno - 4, node.lineno)):
                    continue
                silent.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not silent
