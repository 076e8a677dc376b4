"""The paper's statements about layered plays as property tests.

Random small explicit flat games (≤ 12 layer-0 system states, ≤ 3 environment states, serial)
with random layerings of 2 or 3 layers (random α_s, α_e and restrictions r^l_ν) and random
plays of them; the abstract and local game graphs come from :mod:`hrspec.hierarchy.reference`.
Also random plays of a small ``.hrs`` world, checked against the world's lazy local games.

* Proposition ``prop:Play-l``: every projected play π̆^l is a play of G^l.
* Proposition ``prop:playGly_simple``: every local projected play π̆↓^l(m) is a play of
  G^l_{π̆^{l+1}_y(m)}.
* Lemma ``lem:kappallp1``: range κ^{l+1} ⊆ range κ^l and max κ^l ≥ max κ^{l+1}.
* Lemma ``lem:CondReach``: see :func:`test_cond_reach_on_random_local_plays`.
* (``equ:ConcatSpec``) on local plays: membership in the φ·ψ automaton equals the set definition.

``hrspec.hierarchy.plays`` takes κ^0 to be the identity, as the paper does: stutter steps
(y(k) = y(k−1)) stay in layer-0 projections (see :func:`test_layer0_projection_keeps_stutter_steps`).
"""

from __future__ import annotations

import functools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.world import WorldLayering
from hrspec.hierarchy.plays import (ExplicitLayering, abstract_play, kappa_between,
                                    local_projected_plays, projected_play, timescale)
from hrspec.hierarchy.reference import (ExplicitGameGraph, abstract_game_graphs, is_play,
                                        local_game_graph, graph_post, truly_local)
from hrspec.hierarchy.specs import SEMANTICS, context_atom, local_spec, psi_formula
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.world import context_of, flat_game, load_spec, local_game
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# --------------------------------------------------------------------------- random games


@st.composite
def subsets(draw, universe):
    """A non-empty subset of ``universe``."""
    return frozenset(draw(st.lists(st.sampled_from(universe), min_size=1, max_size=len(universe))))


@st.composite
def layered_games(draw):
    """(flat game, layering) with 1 or 2 layers above 0; states are ints."""
    n_y = draw(st.integers(2, 12))
    n_x = draw(st.integers(1, 3))
    top = draw(st.integers(1, 2))
    ys, xs = tuple(range(n_y)), tuple(range(n_x))
    rooms = draw(st.lists(st.integers(0, 3), min_size=n_y, max_size=n_y))
    room_ids = sorted(set(rooms))
    floors = dict(zip(room_ids, draw(st.lists(st.integers(0, 1), min_size=len(room_ids),
                                               max_size=len(room_ids)))))
    e1 = {(x, y): draw(st.integers(0, 2)) for x in xs for y in ys}
    e2 = {(x, r): draw(st.integers(0, 1)) for x in range(3) for r in room_ids}
    alpha_s = [lambda y, t=tuple(rooms): t[y], lambda r, f=floors: f[r]][:top]
    alpha_e = [lambda x, y, t=e1: t[(x, y)], lambda x, r, t=e2: t[(x, r)]][:top]
    restrict = []
    for _layer in range(top):
        if draw(st.booleans()):
            restrict.append(lambda nu, x: x)
        else:
            table = {(nu, x): draw(st.integers(0, 2)) for nu in range(4) for x in range(3)}
            restrict.append(lambda nu, x, t=table: t[(nu, x)])
    layering = ExplicitLayering(tuple(alpha_s), tuple(alpha_e), tuple(restrict))
    d_e = {(x, y): draw(subsets(xs)) for x in xs for y in ys}
    d_s = {(x, y): draw(subsets(ys)) for x in xs for y in ys}
    return ExplicitGameGraph(xs, ys, d_e, d_s), layering


@st.composite
def plays_of(draw, game: ExplicitGameGraph, stutter_free: bool | None = None):
    """A random finite play of ``game`` (stutter-free: y(k) ≠ y(k−1), stopping if impossible)."""
    if stutter_free is None:
        stutter_free = draw(st.booleans())
    x, y = draw(st.sampled_from(game.env_states)), draw(st.sampled_from(game.sys_states))
    play = [(x, y)]
    for a, b in draw(st.lists(st.tuples(st.integers(0, 99), st.integers(0, 99)), max_size=24)):
        env = sorted(game.env_moves(x, y))
        x1 = env[a % len(env)]
        sys = sorted(game.sys_moves(x1, y) - ({y} if stutter_free else set()))
        if not sys:
            break
        x, y = x1, sys[b % len(sys)]
        play.append((x, y))
    return play


@st.composite
def game_and_play(draw):
    game, layering = draw(layered_games())
    play = draw(plays_of(game))
    assert is_play(game, play)
    return game, layering, play


@functools.cache
def psi_automaton(context: str, target: str):
    return ltlf_to_dfa(psi_formula(context, target))


def name(nu) -> str:
    return f"n{nu}"


# --------------------------------------------------------------------------- prop:Play-l


@pytest.mark.slow
@SETTINGS
@given(game_and_play())
def test_projected_plays_are_plays_of_the_abstract_game_graphs(case):
    """Proposition prop:Play-l: π̆^l ∈ Plays(G^l) for every layer l."""
    game, layering, play = case
    graphs = abstract_game_graphs(game, layering)
    assert is_play(graphs[0], play)  # κ^0 is the identity: π̆^0 = π
    assert projected_play(layering, play, 0) == play
    for layer in range(1, layering.top + 1):
        assert is_play(graphs[layer], projected_play(layering, play, layer)), layer


# --------------------------------------------------------------------------- prop:playGly_simple


def own_context_pieces(layering, play, layer):
    """π̆↓^l of ``plays.local_projected_plays`` with the first letter of every piece m > 0
    restricted to the piece's own context π̆^{l+1}_y(m) instead of the context left."""
    pieces = local_projected_plays(layering, play, layer)
    proj = projected_play(layering, play, layer)
    marks = kappa_between(timescale(abstract_play(layering, play, layer), layer),
                          timescale(abstract_play(layering, play, layer + 1), layer + 1))
    out = [pieces[0]]
    for (context, piece), start in zip(pieces[1:], marks[1:]):
        x, y = proj[start]
        assert piece[0][1] == y
        out.append((context, [(layering.restrict(layer, context, x), y)] + piece[1:]))
    return out


@pytest.mark.slow
@SETTINGS
@given(game_and_play())
def test_local_projected_plays_are_plays_of_the_local_game_graphs(case):
    """Proposition prop:playGly_simple: π̆↓^l(m) ∈ Plays(G^l_{π̆^{l+1}_y(m)}) for l < L, and
    π̆↓^L(0) = π̆^L ∈ Plays(G^L).

    Read with the first letter of π̆↓^l(m), m > 0, restricted to its own context: by
    (equ:pld) that letter is restricted to the context being left (Example exp:plPdm), which
    need not be a state of X^l_ν at all (see
    :func:`test_first_letter_restricted_to_the_context_left_is_not_local`). With the literal
    reading of (equ:Yla) the proposition needs Assumption ass:Xbinlnu, checked when it holds."""
    game, layering, play = case
    graphs = abstract_game_graphs(game, layering)
    for layer in range(layering.top):
        pieces = own_context_pieces(layering, play, layer)
        upper = projected_play(layering, play, layer + 1)
        assert [c for c, _ in pieces] == [y for _, y in upper]
        for context, piece in pieces:
            local = local_game_graph(graphs, layering, layer, context)
            assert is_play(local, piece), (layer, context, piece)
            assert piece[0][1] in local.inside
            if truly_local(graphs[layer], layering, layer, context):
                literal = local_game_graph(graphs, layering, layer, context, literal_exits=True)
                assert is_play(literal, piece), (layer, context, piece)
    ((context, top_play),) = local_projected_plays(layering, play, layering.top)
    assert context is None
    assert is_play(local_game_graph(graphs, layering, layering.top, None), top_play)


def test_first_letter_restricted_to_the_context_left_is_not_local():
    """Two rooms (tens digit) each seeing only its own obstacles: the letter shared by the two
    local plays carries room 0's obstacles, which is not an env state of room 1's local game."""
    cells = (1, 2, 11, 12)
    envs = (frozenset({2}), frozenset({12}), frozenset({2, 12}))
    game = ExplicitGameGraph(envs, cells, {(x, y): set(envs) for x in envs for y in cells},
                             {(x, y): {1: {2}, 2: {11}, 11: {12}, 12: {11}}[y]
                              for x in envs for y in cells})
    layering = ExplicitLayering((lambda y: y // 10,), (lambda x, y: x,),
                                (lambda nu, x: frozenset(c for c in x if c // 10 == nu),))
    graphs = abstract_game_graphs(game, layering)
    both = frozenset({2, 12})
    play = [(both, 1), (both, 2), (both, 11), (both, 12)]
    (_, p0), (c1, p1) = local_projected_plays(layering, play, 0)
    assert p1[0] == (frozenset({2}), 11) and c1 == 1
    room1 = local_game_graph(graphs, layering, 0, 1)
    assert frozenset({2}) not in room1.graph.env_states and not is_play(room1, p1)
    assert is_play(room1, own_context_pieces(layering, play, 0)[1][1])


# --------------------------------------------------------------------------- lem:kappallp1


@pytest.mark.slow
@SETTINGS
@given(game_and_play())
def test_upper_timescale_events_are_lower_events(case):
    """Lemma lem:kappallp1: range κ^{l+1} ⊆ range κ^l and max κ^l ≥ max κ^{l+1}."""
    _, layering, play = case
    kappas = [timescale(abstract_play(layering, play, l), l) for l in range(layering.top + 1)]
    assert kappas[0] == list(range(len(play)))
    for low, high in zip(kappas, kappas[1:]):
        assert set(high) <= set(low) and max(low) >= max(high)


# --------------------------------------------------------------------------- lem:CondReach


def in_psi(local, layering, layer, context, target, piece) -> bool:
    """ψ^l_ν(ν') by its set definition (equ:psi) for a play of G^l_ν: for ν' ≠ ν the last
    system state is in Y↑(ν) ∩ Y↓(ν'); for ν' = ν (over finite prefixes) every state is in Y↓(ν)."""
    if target == context:
        return all(y in local.inside for _, y in piece)
    last = piece[-1][1]
    return last in local.exits and layering.alpha_s(layer + 1, last) == target


def word_of(layering, layer, piece) -> list[frozenset[str]]:
    """Labels: ``a`` iff the env state is 0, ``b`` iff the system state is even, and the
    context atom of the context the system state belongs to."""
    out = []
    for x, y in piece:
        label = {context_atom(name(layering.alpha_s(layer + 1, y)))}
        if x == 0:
            label.add("a")
        if y % 2 == 0:
            label.add("b")
        out.append(frozenset(label))
    return out


@st.composite
def local_cases(draw):
    """A random layer-l local game G^l_ν (l < L), a target ν' ∈ Post^{l+1}(ν) ∪ {ν} and a
    random play of G^l_ν starting inside."""
    game, layering = draw(layered_games())
    graphs = abstract_game_graphs(game, layering)
    layer = draw(st.integers(0, layering.top - 1))
    context = draw(st.sampled_from(graphs[layer + 1].sys_states))
    local = local_game_graph(graphs, layering, layer, context)
    target = draw(st.sampled_from(sorted(graph_post(graphs[layer + 1], context) | {context})))
    x = draw(st.sampled_from(local.graph.env_states))
    y = draw(st.sampled_from(sorted(local.inside)))
    piece = [(x, y)]
    for a, b in draw(st.lists(st.tuples(st.integers(0, 99), st.integers(0, 99)), max_size=12)):
        env = sorted(local.env_moves(x, y))
        if not env:
            break
        x1 = env[a % len(env)]
        sys = sorted(local.sys_moves(x1, y))
        if not sys:
            break
        x, y = x1, sys[b % len(sys)]
        piece.append((x, y))
    assert is_play(local, piece)
    return layering, layer, context, local, target, piece


@pytest.mark.slow
@SETTINGS
@given(local_cases())
def test_cond_reach_on_random_local_plays(case):
    """Lemma lem:CondReach: for π = (x, y) ∈ Plays(G^l_ν) with y(0) ∈ Y↓(ν) and ν' ≠ ν,
    π ∈ ψ^l_ν(ν') iff π is finite, y(k) ∈ Y↓(ν) for all k < last, and the last system
    state is in Y↑(ν) ∩ Y↓(ν').

    Also: the automaton of ``psi_formula(ν, ν')`` accepts the labelled play exactly when
    π ∈ ψ^l_ν(ν') (both cases of equ:psi, ν = ν' read over finite prefixes)."""
    layering, layer, context, local, target, piece = case
    member = in_psi(local, layering, layer, context, target, piece)
    if target != context:
        ys = [y for _, y in piece]
        rhs = (all(y in local.inside for y in ys[:-1]) and ys[-1] in local.exits
               and layering.alpha_s(layer + 1, ys[-1]) == target)
        assert member == rhs
    dfa = psi_automaton(name(context), name(target))
    assert dfa.accepts(word_of(layering, layer, piece)) == member


@pytest.mark.slow
@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(local_cases(), formulas(atoms=("a", "b"), max_depth=2), st.sampled_from(SEMANTICS))
def test_local_spec_on_random_local_plays(case, task, semantics):
    """(equ:ConcatSpec) with φ^l_ν a set of words over inside letters (equ:PhiallR): under
    ``prefix`` a local play is accepted iff it splits as ξ·ξ' with ξ a non-empty word of
    inside letters in φ and last(ξ)·ξ' ∈ ψ^l_ν(ν') (set definition, over all split points);
    under ``whole`` iff its inside part (every letter but an exit letter) is in φ and the
    play is in ψ^l_ν(ν')."""
    layering, layer, context, local, target, piece = case
    word = word_of(layering, layer, piece)
    inside = [y in local.inside for _, y in piece]
    if semantics == "prefix":
        expected = any(all(inside[:i]) and ltlf_holds(task, word[:i])
                       and in_psi(local, layering, layer, context, target, piece[i - 1:])
                       for i in range(1, len(piece) + 1))
    else:
        part = len(piece) - 1 if target != context else len(piece)
        expected = (part >= 1 and all(inside[:part]) and ltlf_holds(task, word[:part])
                    and in_psi(local, layering, layer, context, target, piece))
    dfa = local_spec(ltlf_to_dfa(task), name(context), name(target), semantics)
    assert dfa.accepts(word) == expected


@SETTINGS
@given(game_and_play())
def test_finished_local_plays_reach_the_next_context(case):
    """In the proof of lem:SoundnessRecursivePlay:A, lem:playGly and lem:CondReach give
    π̆↓^l(m−1) ∈ ψ^l_ν(ν') for ν = π̆^{l+1}_y(m−1), ν' = π̆^{l+1}_y(m)."""
    game, layering, play = case
    graphs = abstract_game_graphs(game, layering)
    for layer in range(layering.top):
        pieces = local_projected_plays(layering, play, layer)
        for (context, piece), (target, _) in zip(pieces, pieces[1:]):
            local = local_game_graph(graphs, layering, layer, context)
            assert in_psi(local, layering, layer, context, target, piece)
            dfa = psi_automaton(name(context), name(target))
            assert dfa.accepts(word_of(layering, layer, piece))


# --------------------------------------------------------------------------- κ^0


def test_layer0_projection_keeps_stutter_steps():
    """The paper's κ^0 is the identity, so π̆^0 = π even with stutter steps; with an environment
    that cannot jump two steps at once, dropping them would not give a play of G^0."""
    game = ExplicitGameGraph((0, 1, 2), (0, 1), {(0, 0): {1}, (1, 0): {2}, (2, 0): {0},
                                                 (0, 1): {0}, (1, 1): {1}, (2, 1): {2}},
                             {(x, y): {0, 1} for x in range(3) for y in range(2)})
    layering = ExplicitLayering((lambda y: 0,), (lambda x, y: 0,))
    play = [(0, 0), (1, 0), (2, 1)]
    assert is_play(game, play)
    assert projected_play(layering, play, 0) == play
    assert is_play(game, projected_play(layering, play, 0))


# --------------------------------------------------------------------------- worlds

WORLD = "\n".join([
    "spec t", "world w {",
    "  floor f0 {", '    map """', "      #######", "      #aa1bb#", "      #@B#^b#", "      #2#####",
    "      #cc####", "      #######",
    '    """', "    legend {", "      a = room ra", "      b = room rb", "      c = room rc",
    "      1 = door d1", "      2 = door d2",
    "      @ = start in ra", "      B = item i0 in ra", "      ^ = stair s in rb", "    }", "  }",
    "  floor f1 {", '    map """', "      #####", "      #^ee#", "      #####", '    """',
    "    legend {", "      e = room re", "      ^ = stair s in re", "    }", "  }",
    "}"]) + "\n"


@pytest.fixture(scope="module")
def small_world():
    world = load_spec(WORLD, "t.hrs").world
    flat = flat_game(world)
    layering = WorldLayering(world)
    return world, flat, layering, abstract_game_graphs(flat, layering)


def in_world_local_game(g, piece) -> bool:
    """Whether ``piece`` is a play of the world's lazy local game ``g``."""
    states = lambda y: g.is_inside(y) or g.is_exit(y)  # noqa: E731
    if not all(states(y) and x <= frozenset(g.env_atoms) for x, y in piece):
        return False
    return all(x1 in g.env_moves(x0, y0) and y1 in g.sys_moves(x1, y0)
               for (x0, y0), (x1, y1) in zip(piece, piece[1:]))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(st.data())
def test_world_plays(small_world, data):
    """prop:Play-l, prop:playGly_simple and lem:kappallp1 on random plays of a small world,
    with the world's own lazy local games (and the reference ones)."""
    world, flat, layering, graphs = small_world
    game = graphs[0]
    start = (data.draw(st.sampled_from(game.env_states)), flat.initial)
    play = [start]
    for a, b in data.draw(st.lists(st.tuples(st.integers(0, 99), st.integers(0, 99)), max_size=30)):
        x, y = play[-1]
        env = sorted(game.env_moves(x, y), key=sorted)
        x1 = env[a % len(env)]
        sys = sorted(game.sys_moves(x1, y) - {y})
        play.append((x1, sys[b % len(sys)]))
    kappas = [timescale(abstract_play(layering, play, l)) for l in range(3)]
    assert kappas[0] == list(range(len(play)))
    for low, high in zip(kappas, kappas[1:]):
        assert set(high) <= set(low) and max(low) >= max(high)
    for layer in range(3):
        assert is_play(graphs[layer], projected_play(layering, play, layer))
        pieces = (own_context_pieces(layering, play, layer) if layer < 2
                  else local_projected_plays(layering, play, layer))
        for context, piece in pieces:
            ctx = world.name if context is None else context
            assert in_world_local_game(local_game(world, layer, ctx), piece), (layer, ctx, piece)
            assert is_play(local_game_graph(graphs, layering, layer, context), piece)
            if layer < 2:
                assert all(context_of(world, layer, y) == ctx for _, y in piece[:-1])
