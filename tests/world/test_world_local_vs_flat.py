"""Local game graphs of worlds vs. the paper's definitions applied to the flat layer-0 game.

The reference (:mod:`hrspec.hierarchy.reference`) explores the explicit flat game
(``flat_game``) to build the abstract game graphs of Def. ``def:Gl`` (all plays, from every
start state and triggering instant, up to the next change of the abstract system state), then
restricts them per context as in Def. ``def:Gly``; the lazy ``local_game`` must give exactly
the same states and transitions.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.world import WorldLayering
from hrspec.hierarchy.reference import (abstract_game_graphs, local_game_graph, truly_local)
from hrspec.hierarchy.reference import graph_post as post_ref
from hrspec.world import alpha_s, contexts, flat_game, load_spec, local_game, post

LETTERS = "abcdefgh"


@st.composite
def small_worlds(draw):
    """Text of a random valid spec: 1–2 floors of rooms in a grid, ≤ 4 doors, ≤ 2 items."""
    n_floors = draw(st.integers(1, 2))
    door_budget = 4
    floors = []
    for _fi in range(n_floors):
        nr, nc = draw(st.sampled_from([(1, 1), (1, 2), (1, 3), (2, 1), (2, 2)]))
        h, w = draw(st.integers(1, 2)), draw(st.integers(1, 2))
        H, W = nr * (h + 1) + 1, nc * (w + 1) + 1
        grid = [["#"] * W for _ in range(H)]
        rooms = {}
        for i in range(nr):
            for j in range(nc):
                g = LETTERS[i * nc + j]
                cells = [(1 + i * (h + 1) + a, 1 + j * (w + 1) + b) for a in range(h) for b in range(w)]
                rooms[g] = cells
                for r, c in cells:
                    grid[r][c] = g
        walls = []
        for i in range(nr):
            for j in range(nc):
                if j + 1 < nc:
                    walls += [(1 + i * (h + 1) + a, (j + 1) * (w + 1)) for a in range(h)]
                if i + 1 < nr:
                    walls += [((i + 1) * (h + 1), 1 + j * (w + 1) + b) for b in range(w)]
        k = draw(st.integers(0, min(door_budget, len(walls))))
        doors = draw(st.permutations(walls))[:k] if walls else []
        door_budget -= len(doors)
        floors.append(dict(grid=grid, rooms=rooms, doors=doors))
    # specials: only in rooms with >= 2 cells, never on a room's last letter cell
    free = [(fi, g, rc) for fi, f in enumerate(floors) for g, cells in f["rooms"].items()
            if len(cells) >= 2 for rc in cells[1:]]
    n_items = draw(st.integers(0, 2))
    need = n_items + 1 + (2 if n_floors == 2 else 0)
    if len(free) < need:
        n_items = max(0, len(free) - 1 - (2 if n_floors == 2 else 0))
    picks = draw(st.permutations(free)) if free else []
    specials = []  # (floor index, glyph, room glyph, cell, legend text)

    if n_floors == 2:
        s0 = next((p for p in picks if p[0] == 0), None)
        s1 = next((p for p in picks if p[0] == 1), None)
        if s0 is not None and s1 is not None:
            specials.append((0, "^", s0[1], s0[2], "stair s in"))
            specials.append((1, "^", s1[1], s1[2], "stair s in"))
            picks = [p for p in picks if p not in (s0, s1)]
    if not picks:
        return None  # only 1-cell rooms left: no cell for the start
    start = picks.pop(0)
    for n in range(n_items):
        if not picks:
            break
        p = picks.pop(0)
        specials.append((p[0], "BC"[n], p[1], p[2], f"item i{n} in"))
    text = ["spec gen", "world w {"]
    for fi, f in enumerate(floors):
        grid = [row[:] for row in f["grid"]]
        for k, (r, c) in enumerate(f["doors"]):
            grid[r][c] = str(k + 1)
        legend = [f"      {g} = room r{g}" for g in f["rooms"]]
        legend += [f"      {k + 1} = door d{fi}{k + 1}" for k in range(len(f["doors"]))]
        for sfi, glyph, rg, (r, c), what in specials:
            if sfi == fi:
                grid[r][c] = glyph
                legend.append(f"      {glyph} = {what} r{rg}")
        if start is not None and start[0] == fi:
            r, c = start[2]
            grid[r][c] = "@"
            legend.append(f"      @ = start in r{start[1]}")
        text += [f"  floor f{fi} {{", '    map """'] + ["      " + "".join(row) for row in grid]
        text += ['    """', "    legend {"] + legend + ["    }", "  }"]
    text.append("}")
    return "\n".join(text) + "\n"


def reference_graphs(world, flat):
    """G^0, G^1, G^2 of Def. def:Gl built by the generic reference from the flat game."""
    return abstract_game_graphs(flat, WorldLayering(world), max_states=2_000_000)


def compare_layer(world, graphs, layer):
    """Def. def:Gly applied to the reference G^layer vs local_game for every context."""
    layering = WorldLayering(world)
    for nu in contexts(world, layer):
        g = local_game(world, layer, nu)
        ref = local_game_graph(graphs, layering, layer, None if layer == 2 else nu)
        assert set(g.inside) == ref.inside
        local_envs = set(ref.graph.env_states)
        assert local_envs == set(g.env_states())
        if layer < 2:
            assert set(post(world, layer, nu)) == post_ref(graphs[layer + 1], nu)
        assert set(g.exits) == ref.exits
        for y in ref.inside:
            after_env = set()  # the env states of the system's vertices (x', y)
            at_y = set()  # the env states of the env vertices (x, y)
            for xl in local_envs:
                moves = ref.env_moves(xl, y)
                if moves:
                    at_y.add(xl)
                    assert set(g.env_moves(xl, y)) == moves, (layer, nu, xl, y)
                after_env |= moves
            assert at_y == set(g.env_states_at(y)), (layer, nu, y)
            for xl in after_env:
                assert set(g.sys_moves(xl, y)) == ref.sys_moves(xl, y), (layer, nu, xl, y)
        # Assumption ass:Xbinlnu (truly local): restricting the env keeps every move
        if layer < 2:
            assert truly_local(graphs[layer], layering, layer, nu), (layer, nu)
        for y in ref.exits:
            assert g.sys_moves(next(iter(local_envs)), y) == ()
            assert alpha_s(world, layer + 1, y) != nu and g.exit_context(y) in post(world, layer, nu)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_worlds())
def test_local_games_match_flat_game(text):
    if text is None:
        return
    loaded = load_spec(text, "gen.hrs")
    world = loaded.world
    flat = flat_game(world, max_states=100_000)
    graphs = reference_graphs(world, flat)
    for layer in (0, 1, 2):
        compare_layer(world, graphs, layer)


def test_generator_covers_doors_items_and_stairs():
    """The reference comparison on one hand-written world with 4 doors, 2 items and a stair."""
    text = "\n".join([
        "spec t", "world w {",
        "  floor f0 {", '    map """',
        "      #######",
        "      #aa1bb#",
        "      #@B#^C#",
        "      #2###3#",
        "      #cc4dd#",
        "      #######", '    """',
        "    legend {", "      a = room ra", "      b = room rb", "      c = room rc",
        "      d = room rd", "      1 = door d1", "      2 = door d2", "      3 = door d3",
        "      4 = door d4", "      @ = start in ra", "      B = item i0 in ra",
        "      ^ = stair s in rb", "      C = item i1 in rb", "    }", "  }",
        "  floor f1 {", '    map """', "      ####", "      #^e#", "      ####", '    """',
        "    legend {", "      e = room re", "      ^ = stair s in re", "    }", "  }",
        "}"]) + "\n"
    world = load_spec(text, "t.hrs").world
    assert len(world.doors) == 4 and len(world.items) == 2 and len(world.stairs) == 1
    flat = flat_game(world)
    graphs = reference_graphs(world, flat)
    # by hand: from room ra holding nothing, the observed holding set may grow by i0 only,
    # and the env state observes ra's doors d1 and d2 (each open or closed), no other door
    ge = graphs[1].env_moves(frozenset({"closed_d1", "closed_d2"}), "f0.ra")
    assert frozenset({"holding_i0", "closed_d1", "closed_d2"}) in ge
    assert not any("holding_i1" in x for x in ge)
    assert {frozenset(a[-2:] for a in x if not a.startswith("holding_")) for x in ge} == {
        frozenset({"d1", "d2"})}
    assert len(ge) == 8
    for layer in (0, 1, 2):
        compare_layer(world, graphs, layer)
