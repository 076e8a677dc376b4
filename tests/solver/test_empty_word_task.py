"""A task that the empty word satisfies is not done before the play has read a letter."""

from hrspec.games.arena import Arena
from hrspec.grammar.formula import parse_formula
from hrspec.solver.assume_admissible import solve_assume_admissible
from hrspec.translators.ltlf2dfa import ltlf_to_dfa


def test_epsilon_accepting_task_is_not_done_at_the_first_vertex():
    # s0 (env, labelled a) -> t (sys) -> g (env, labelled b, absorbing) ; t -> s0
    arena = Arena.from_edges(
        [("s0", 1, ["a"]), ("t", 0, []), ("g", 1, ["b"]), ("u", 0, [])],
        [("s0", "t"), ("t", "g"), ("t", "s0"), ("g", "u"), ("u", "g")])
    task = ltlf_to_dfa(parse_formula("a -> F b", logic="ltlf"))  # ε satisfies a -> F b
    sol = solve_assume_admissible(arena, task, concept="winning", initial="s0")
    assert sol.realizable
    assert not sol.strategy.won(["s0"])  # the letter a makes the task pending
    assert sol.strategy.move(["s0"], "t") == arena.index("g")
