"""How :mod:`hrspec.automata.bdd` imports dd: the pure-Python modules that ``dd.cudd`` imports
for features hrspec does not use run on their first use, and dd works as if imported as
usual; when that cannot be arranged, dd is imported as usual."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path


def _run(code: str, env: dict[str, str] | None = None) -> dict:
    """The JSON that ``code`` prints last in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                         text=True, check=True, env=env)
    assert out.stderr == "", out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_dd_parser_copy_and_file_formats_are_not_run_at_import():
    got = _run("""
        import json, sys
        import hrspec.automata.bdd as b
        import dd
        print(json.dumps({"loaded": sorted(m for m in ("ply", "astutils", "shelve")
                                           if m in sys.modules),
                          "names": [n for n in b.LAZY_DD_MODULES if n in sys.modules],
                          "attrs": [getattr(dd, n[3:]) is sys.modules[n]
                                    for n in b.LAZY_DD_MODULES],
                          "cudd": dd.BDD is sys.modules["dd.cudd"].BDD}))
        """)
    assert got["loaded"] == []
    assert len(got["names"]) == 5 and all(got["attrs"]) and got["cudd"]


def test_dd_works_as_usual_after_hrspec_imported_it(tmp_path):
    path = str(tmp_path / "u.json")
    got = _run(f"""
        import json, sys, types
        import hrspec.automata.bdd
        import dd.autoref, dd.bdd, dd.cudd
        c = dd.cudd.BDD()                       # dd._utils: the memory check
        c.declare("x", "y")
        u = c.add_expr(r"x /\\ ~ y")           # dd._parser
        same = u == c.var("x") & ~c.var("y")
        a = dd.autoref.BDD()                    # the pure-Python BDD
        a.declare("x", "y")
        v = c.copy(u, a)                        # dd._copy
        back = dd._copy.copy_bdd(v, c) == u
        c.dump({path!r}, [u])                   # dd._copy: JSON file
        loaded = c.load({path!r})[0] == u
        mods = ("dd._copy", "dd._parser", "dd._utils", "dd.autoref", "dd.bdd")
        print(json.dumps({{"same": same, "back": back, "loaded": loaded,
                          "expr": v == a.add_expr(r"x /\\ ~ y"), "plain": [type(sys.modules[m]) is types.ModuleType
                                                         for m in mods],
                          "loader": type(dd._copy.__loader__).__name__,
                          "networkx": "networkx" in sys.modules}}))
        """)
    assert got["same"] and got["back"] and got["loaded"]
    assert got["expr"]
    assert all(got["plain"]) and got["loader"] == "SourceFileLoader"
    assert not got["networkx"]  # hidden from dd's own modules, as before


def test_first_use_from_several_threads_at_once():
    got = _run("""
        import json, threading
        import hrspec.automata.bdd
        import dd
        barrier, seen = threading.Barrier(4), []
        def use():
            barrier.wait()
            seen.append(callable(dd._parser.add_expr) and callable(dd.autoref.BDD))
        threads = [threading.Thread(target=use) for _ in range(4)]
        for t in threads: t.start()
        for t in threads: t.join()
        print(json.dumps(seen))
        """)
    assert got == [True] * 4


def test_dd_imported_before_hrspec_is_left_as_it_is():
    got = _run("""
        import json, sys, types
        import dd.autoref
        import hrspec.automata.bdd as b
        print(json.dumps([type(sys.modules[n]) is types.ModuleType for n in b.LAZY_DD_MODULES]
                         + ["ply" in sys.modules]))
        """)
    assert all(got)


def test_nothing_is_put_in_place_when_a_module_cannot_be_found():
    got = _run("""
        import json, sys
        import hrspec.automata.bdd as b
        kept = {m: sys.modules.pop(m) for m in list(sys.modules)
                if m == "dd" or m.startswith("dd.")}
        missing = b._place_lazy_modules(("dd._copy", "dd._no_such_module"))
        left = [m for m in sys.modules if m.startswith("dd.")]
        found = b._place_lazy_modules(("dd._copy",))
        print(json.dumps({"missing": list(missing), "left": left, "found": list(found),
                          "lazy": type(sys.modules["dd._copy"]).__name__}))
        """)
    assert got["missing"] == [] and got["left"] == []
    assert got["found"] == ["dd._copy"] and got["lazy"] == "_LazyModule"


def test_a_failing_import_with_lazy_modules_falls_back_to_the_usual_import(tmp_path):
    """A dd whose CUDD module cannot live with lazy modules (here a stand-in package that
    refuses them) is imported again as usual."""
    package = tmp_path / "dd"
    package.mkdir()
    (package / "__init__.py").write_text("import dd.cudd as _bdd\nBDD = _bdd.BDD\n")
    (package / "cudd.py").write_text(textwrap.dedent("""
        import sys, types
        from dd import _copy
        if type(sys.modules["dd._copy"]) is not types.ModuleType:
            raise ImportError("no lazy modules here")
        BDD = _copy.BDD
        """))
    (package / "_copy.py").write_text("RUNS = 1\nclass BDD:\n    pass\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), str(_root())])}
    got = _run("""
        import json, sys, types
        import hrspec.automata.bdd as b
        for name in [m for m in sys.modules if m == "dd" or m.startswith("dd.")]:
            del sys.modules[name]
        cudd = b._import_cudd(("dd._copy",))
        print(json.dumps({"file": cudd.__file__, "plain": type(sys.modules["dd._copy"]).__name__,
                          "runs": sys.modules["dd._copy"].RUNS}))
        """, env)
    assert got["file"] == str(package / "cudd.py")
    assert got["plain"] == "module" and got["runs"] == 1


def _root() -> Path:
    return Path(__file__).resolve().parents[2]
