"""The layout keeps its promises: no import cycle, short modules, Case composes runs without asking which kind it
holds, and the generated references and the README's controller list agree with the code."""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
SRC = ROOT / "src"
PACKAGE = SRC / "quartercar"
MAX_LINES = 600


def _module(path: Path) -> tuple[str, bool]:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    package = parts[-1] == "__init__"
    return ".".join(parts[:-1] if package else parts), package


def import_graph() -> dict[str, set[str]]:
    """Module -> the quartercar modules it imports: at module level, inside functions and under TYPE_CHECKING alike
    (``ast.walk`` sees every import statement); ``from package import name`` counts the submodule when ``name`` is
    one, else the package."""
    modules = {_module(p)[0]: p for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        _, package = _module(path)
        base = name.split(".") if package else name.split(".")[:-1]
        edges = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    parent = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                    target = ".".join(parent + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if not target.startswith("quartercar"):
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    edges.add(sub if sub in modules else target)
            elif isinstance(node, ast.Import):
                edges.update(a.name for a in node.names if a.name.startswith("quartercar"))
        graph[name] = {e for e in edges if e in modules and e != name}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_the_import_graph_has_no_cycle():
    graph = import_graph()
    assert len(graph) > 80 and "quartercar.engine.loop" in graph["quartercar.engine.runners"]
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_source_file_is_longer_than_600_lines():
    long = {
        str(p.relative_to(SRC)): n for p in PACKAGE.rglob("*.py") if (n := len(p.read_text().splitlines())) > MAX_LINES
    }
    assert long == {}


def _code(path: Path) -> str:
    """The source without docstrings and comments (a docstring may show a call as an example)."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
                body[0].value.value = ""
    return ast.unparse(tree)


@pytest.mark.parametrize(
    "where, calls",
    [
        ("studies", ("closed_loop(", "simulate_loop(", "LiftedPlant(", "build_model(")),
        ("report", ("closed_loop(", "simulate_loop(", "LiftedPlant(", "build_model(")),
        ("cli.py", ("closed_loop(", "simulate_loop(", "LiftedPlant(", "build_model(")),
        ("control", ("simulate_loop(", "LiftedPlant(", "build_model(")),
    ],
)
def test_runs_are_assembled_by_case_methods(where, calls):
    """Studies, reports and the CLI build runs with Case's methods; controller code builds no model or loop (a design
    function may still check its own closed-loop poles)."""
    paths = [PACKAGE / where] if where.endswith(".py") else sorted((PACKAGE / where).rglob("*.py"))
    found = []
    for path in paths:
        code = _code(path)
        for call in calls:
            for match in re.finditer(rf"(?<![\w.]){re.escape(call)}", code):
                found.append(f"{path.relative_to(SRC)}: {call}")
    assert found == []


def test_case_never_asks_which_kind_it_holds():
    code = _code(PACKAGE / "case.py")
    for pattern in (r"\.semi_active", r"as_built", r"kind\.name\s*==", r"isinstance\(self\.controller", r"Spec\)\s*:"):
        assert not re.search(pattern, code), pattern


def test_the_key_references_are_what_the_specs_generate():
    from quartercar.report.reference import scenario_reference, sweep_reference

    assert (ROOT / "docs" / "scenario.md").read_text() == scenario_reference(), "python -m quartercar.report.reference"
    assert (ROOT / "docs" / "sweep.md").read_text() == sweep_reference(), "python -m quartercar.report.reference"


def test_the_readme_lists_every_built_in_controller_kind():
    from quartercar.control.kinds import BUILT_IN

    readme = (ROOT / "README.md").read_text()
    sentence = re.search(r"^Controllers: (.*?),\s+or your own", readme, re.S | re.M).group(1)
    listed = set(re.findall(r"`([\w-]+)`", sentence))
    assert listed == {kind.name for kind in BUILT_IN}


def test_no_large_file_is_tracked_outside_the_data_folders():
    """A file over 1 MB belongs to the examples' or the tests' data or the package's own data; anything else
    (a wheel, a results folder) would ride along in every checkout."""
    import subprocess

    root = Path(__file__).parents[1]
    if not (root / ".git").exists():
        pytest.skip("not a git checkout: nothing is tracked")
    allowed = ("examples/", "tests/data/", "src/quartercar/data/")
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True).stdout
    large = [
        name
        for name in tracked.decode().split("\0")
        if name and (root / name).is_file() and (root / name).stat().st_size > 1_000_000
    ]
    assert [name for name in large if not name.startswith(allowed)] == []
