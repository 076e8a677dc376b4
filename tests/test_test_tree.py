"""The test tree mirrors the package: each directory of ``tests/`` is named after a package of
``hrspec/`` (or is one of the suite's own: the oracles, the fixtures, the fuzzers), and no test
module imports another test module. What tests share lives in modules that are not tests:
hypothesis strategies in ``tests/strategies.py``, random worlds in ``tests/worlds.py``,
reference semantics in ``tests/oracles/``.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Directories of tests/ with no namesake in hrspec/.
SUITE_OWN = frozenset({"oracles", "fixtures", "fuzz"})


def orphan_packages(tests: Path, package: Path) -> list[str]:
    """Directories of ``tests`` without a namesake package in ``package``, the suite's own aside."""
    return sorted(d.name for d in tests.iterdir()
                  if d.is_dir() and not d.name.startswith((".", "_")) and d.name not in SUITE_OWN
                  and not (package / d.name / "__init__.py").is_file())


def _module_file(tests: Path, dotted: str) -> Path | None:
    """The file of the test-tree module ``tests.a.b`` (a module or a package), or None."""
    parts = dotted.split(".")[1:]
    base = tests.joinpath(*parts)
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if parts and candidate.is_file():
            return candidate
    return base if base.is_dir() else None


def _is_test_module(name: str) -> bool:
    return name.startswith("test_")


def _problems_of_import(tests: Path, node: ast.Import | ast.ImportFrom) -> list[str]:
    if isinstance(node, ast.Import):
        pairs = [(alias.name, None) for alias in node.names]
    elif node.module is None or node.level:
        return ["relative import"]
    else:
        pairs = [(node.module, alias.name) for alias in node.names]
    problems = []
    for module, name in pairs:
        top, _, rest = module.partition(".")
        last = module.rpartition(".")[2]
        if top != "tests":
            if _is_test_module(top) or top == "conftest":
                problems.append(f"test module {module} imported by its bare name")
            continue
        if _module_file(tests, module) is None:
            problems.append(f"{module} is not in the test tree")
        elif _is_test_module(last):
            problems.append(f"test module {module}")
        elif name is not None and _is_test_module(name):
            problems.append(f"test module {module}.{name}")
        elif name is not None and name.startswith("_") and not name.startswith("__"):
            problems.append(f"private name {name} of {module}")
    return problems


def cross_test_imports(tests: Path) -> list[str]:
    """``path:line: problem`` for every import in ``tests`` of a test module (``test_*.py``, by
    any spelling), of a private name of another module of the tree, or of a ``tests.`` module
    that does not exist."""
    found = []
    for path in sorted(tests.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        imports = sorted((node for node in ast.walk(tree)
                          if isinstance(node, ast.Import | ast.ImportFrom)),
                         key=lambda node: node.lineno)
        found += [f"{path.relative_to(tests.parent)}:{node.lineno}: {problem}"
                  for node in imports for problem in _problems_of_import(tests, node)]
    return found


def test_every_test_directory_has_a_namesake_package():
    assert orphan_packages(ROOT / "tests", ROOT / "hrspec") == []


def test_no_test_module_imports_another():
    assert cross_test_imports(ROOT / "tests") == []


def _write(path: Path, text: str = "") -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def test_the_checks_find_a_probe_tree(tmp_path):
    """A made-up tree with one mirrored, one orphan and one suite-own directory, and a test
    module importing in every forbidden way (and in two allowed ones)."""
    pkg, tests = tmp_path / "pkg", tmp_path / "tests"
    for name in ("logic", "cli"):
        _write(pkg / name / "__init__.py")
    _write(pkg / "nested" / "notes.txt")
    _write(tests / "strategies.py", "def _p(): pass\ndef formulas(): pass\n")
    _write(tests / "logic" / "test_a.py", "X = 1\n")
    _write(tests / "nested" / "test_n.py")
    _write(tests / "oracles" / "__init__.py")
    _write(tests / "oracles" / "semantics.py")
    _write(tests / "cli" / "test_c.py", "\n".join([
        "from tests.logic.test_a import X",
        "from tests.logic import test_a",
        "import tests.logic.test_a",
        "from tests.strategies import _p, formulas",
        "from tests.nowhere import y",
        "from test_a import X",
        "from . import helper",
        "from tests.oracles import semantics",
        "def f():",
        "    from tests.logic.test_a import X",
    ]) + "\n")
    assert orphan_packages(tests, pkg) == ["nested"]
    c = "tests/cli/test_c.py"
    assert cross_test_imports(tests) == [
        f"{c}:1: test module tests.logic.test_a",
        f"{c}:2: test module tests.logic.test_a",
        f"{c}:3: test module tests.logic.test_a",
        f"{c}:4: private name _p of tests.strategies",
        f"{c}:5: tests.nowhere is not in the test tree",
        f"{c}:6: test module test_a imported by its bare name",
        f"{c}:7: relative import",
        f"{c}:10: test module tests.logic.test_a",
    ]
