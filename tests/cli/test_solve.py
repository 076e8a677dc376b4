"""``hrspec solve``: the PGSolver solution, determinism with ``--verify``, DOT output, bad input."""

from __future__ import annotations

import pytest

from hrspec.cli import main
from hrspec.formats.pgsolver import parse_pgsolver
from hrspec.solver.parity import zielonka

GAME = 'parity 3;\n0 2 0 1,2 "a";\n1 1 1 0;\n2 3 1 2,0;\n3 0 0 3;\n'


def _expected_solution(text):
    g = parse_pgsolver(text)
    sol = zielonka(g.arena, g.priorities)
    return g, sol


def test_cli_solve_prints_pgsolver_solution(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", str(f)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "paritysol 3;"
    g, sol = _expected_solution(GAME)
    # hand-checked: 2 (odd, loops on priority 3) is won by 1; 0 -> 1 -> 0 sees max 2: won by 0
    assert out[1:] == ["0 0 1;", "1 0 -;", "2 1 2;", "3 0 3;"]
    for line in out[1:]:
        vid, winner, strat = line.rstrip(";").split()
        v = g.ids.index(int(vid))
        assert int(winner) == sol.winner[v]
        if g.arena.owner[v] == sol.winner[v]:
            assert int(strat) in [g.ids[w] for w in g.arena.successors(v)]
        else:
            assert strat == "-"


@pytest.mark.parametrize("algorithm", ["zielonka", "spm"])
def test_cli_solve_is_deterministic_and_verifies(tmp_path, capsys, algorithm):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", "--verify", "-a", algorithm, str(f)]) == 0
    first = capsys.readouterr().out
    assert main(["solve", "--verify", "-a", algorithm, str(f)]) == 0
    assert capsys.readouterr().out == first


def test_cli_solve_dot_colours_both_regions(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", "-o", "dot", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("digraph")
    assert out.count("fillcolor=lightblue") == 3 and out.count("fillcolor=lightcoral") == 1
    assert "v2 -> v2 [style=bold" in out


def test_cli_solve_bad_input_exits_2_without_traceback(tmp_path, capsys):
    f = tmp_path / "bad.pg"
    f.write_text("0 1 0 1;\n1 1 1 5;\n")
    assert main(["solve", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"{f}:2: vertex 1 has successor 5, which is not defined"
    assert main(["solve", str(tmp_path / "missing.pg")]) == 2
    assert "cannot read" in capsys.readouterr().err
