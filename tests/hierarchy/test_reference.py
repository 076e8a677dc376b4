"""The reference construction of abstract and local game graphs on hand-made games.

System states are integers whose tens digit is the room (layer 1) and whose hundreds digit
is the floor (layer 2), as in the property tests.
"""

from __future__ import annotations

import pytest

from hrspec.errors import LimitExceededError
from hrspec.hierarchy.plays import ExplicitLayering, local_projected_plays, projected_play
from hrspec.hierarchy.reference import (ExplicitGameGraph, LocalGameGraph, abstract_game_graph,
                                        abstract_game_graphs, exit_states, game_from_functions,
                                        inside_states, is_play, local_game_graph,
                                        local_game_graphs, graph_post, truly_local)

ROOMS = ExplicitLayering(alpha_s_maps=(lambda y: y // 10,), alpha_e_maps=(lambda x, y: x,))


def corridor(door_needed: bool = True) -> ExplicitGameGraph:
    """Room 0 = {1, 2}, room 1 = {11, 12}; 2 -> 11 only through an open door (env 'o')."""
    moves = {1: {1, 2}, 2: {1, 2}, 11: {11, 12}, 12: {11, 12, 2}}

    def sys(x, y):
        out = set(moves[y])
        if y == 2 and (x == "o" or not door_needed):
            out.add(11)
        return out

    return game_from_functions(("o", "c"), (1, 2, 11, 12), lambda x, y: ("o", "c"), sys)


def test_layer_zero_is_the_flat_game():
    g = corridor()
    assert abstract_game_graph(g, ROOMS, 0) is g


def test_abstract_game_graph_by_hand():
    g1 = abstract_game_graph(corridor(), ROOMS, 1)
    assert set(g1.env_states) == {"o", "c"} and set(g1.sys_states) == {0, 1}
    # a projected play only records changes: no self loops in δs^1
    assert g1.sys_moves("o", 0) == {1} and g1.sys_moves("c", 0) == frozenset()
    assert g1.sys_moves("o", 1) == g1.sys_moves("c", 1) == {0}
    assert all(g1.env_moves(x, y) == {"o", "c"} for x in "oc" for y in (0, 1))


def test_post_inside_exits_and_local_games():
    graphs = abstract_game_graphs(corridor(), ROOMS)
    assert graph_post(graphs[1], 0) == {1} and graph_post(graphs[1], 1) == {0}
    assert inside_states(graphs[0], ROOMS, 0, 0) == {1, 2}
    assert exit_states(graphs[0], graphs[1], ROOMS, 0, 0) == {11}
    local = local_game_graph(graphs, ROOMS, 0, 0)
    assert local.inside == {1, 2} and local.exits == {11}
    assert local.sys_moves("o", 2) == {1, 2, 11} and local.sys_moves("c", 2) == {1, 2}
    assert local.sys_moves("o", 11) == local.env_moves("o", 11) == frozenset()   # exits are sinks
    assert is_play(local, [("c", 1), ("o", 2), ("o", 11)])
    assert not is_play(local, [("c", 1), ("c", 2), ("c", 11)])
    assert not is_play(local, [("o", 11), ("o", 12)])
    top = local_game_graph(graphs, ROOMS, 1, None)
    assert top.graph is graphs[1] and top.exits == frozenset() and top.restrict("o") == "o"
    assert set(local_game_graphs(graphs, ROOMS, 0)) == {0, 1}


def test_restriction_maps_and_local_env_states():
    layering = ExplicitLayering(ROOMS.alpha_s_maps, ROOMS.alpha_e_maps,
                                restrict_maps=(lambda nu, x: x if nu == 0 else "-",))
    graphs = abstract_game_graphs(corridor(), layering)
    assert local_game_graph(graphs, layering, 0, 0).graph.env_states == ("o", "c")
    room1 = local_game_graph(graphs, layering, 0, 1)
    assert room1.graph.env_states == ("-",) and room1.restriction == {"o": "-", "c": "-"}
    assert room1.sys_moves("-", 12) == {11, 12, 2} and room1.exits == {2}


def test_triggering_instants_read_the_previous_system_state():
    """With α_e reading the room just left, the letter of a projected play at a triggering
    instant has an abstract env no time-0 start has: the literal reading of def:Gl misses
    its moves and prop:Play-l fails; the default reading keeps them."""
    layering = ExplicitLayering((lambda y: y // 10,), (lambda x, y: (x, y // 10),))
    flat = corridor(door_needed=False)
    play = [("o", 2), ("o", 11), ("o", 12), ("o", 2)]
    assert is_play(flat, play)
    pp = projected_play(layering, play, 1)
    assert pp == [(("o", 0), 0), (("o", 0), 1), (("o", 1), 0)]
    assert is_play(abstract_game_graph(flat, layering, 1), pp)
    assert not is_play(abstract_game_graph(flat, layering, 1, trigger_starts=False), pp)


def test_literal_exits_need_truly_local_dynamics():
    """If r^0_0 forgets the door that the move 2 -> 11 needs, Assumption ass:Xbinlnu fails
    and the literal (equ:Yla) has no exit; the default reading keeps 11 as an exit."""
    layering = ExplicitLayering(ROOMS.alpha_s_maps, ROOMS.alpha_e_maps,
                                restrict_maps=(lambda nu, x: "c",))
    graphs = abstract_game_graphs(corridor(), layering)
    assert not truly_local(graphs[0], layering, 0, 0)
    assert truly_local(graphs[0], ROOMS, 0, 0)
    play = [("o", 1), ("o", 2), ("o", 11)]
    (ctx, piece), _ = local_projected_plays(layering, play, 0)
    assert ctx == 0 and piece == [("c", 1), ("c", 2), ("c", 11)]
    assert is_play(local_game_graph(graphs, layering, 0, 0), piece)
    literal = local_game_graph(graphs, layering, 0, 0, literal_exits=True)
    assert literal.exits == frozenset() and not is_play(literal, piece)


def test_limits_raise():
    with pytest.raises(LimitExceededError):
        game_from_functions(range(10), range(10), lambda x, y: (x,), lambda x, y: (y,),
                            max_states=99)
    with pytest.raises(LimitExceededError):
        abstract_game_graph(corridor(), ROOMS, 1, max_states=5)


def test_validation():
    with pytest.raises(ValueError):
        ExplicitGameGraph(("a",), (1,), {("a", 1): {"b"}}, {})
    with pytest.raises(ValueError):
        ExplicitGameGraph(("a",), (1,), {}, {("a", 2): {1}})
    with pytest.raises(ValueError):
        ExplicitGameGraph(("a", "a"), (1,), {}, {})
    g = ExplicitGameGraph(("a",), (1,), {("a", 1): {"a"}}, {("a", 1): set()})
    assert not g.is_serial and g.sys_moves("a", 1) == frozenset()
    with pytest.raises(ValueError):
        LocalGameGraph(0, 0, g, frozenset({1}), frozenset({1}), {"a": "a"})
    with pytest.raises(ValueError):
        abstract_game_graph(corridor(), ROOMS, 2)
    with pytest.raises(ValueError):
        local_game_graph(abstract_game_graphs(corridor(), ROOMS), ROOMS, 0, 7)
