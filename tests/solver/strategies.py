"""Shared hypothesis strategies, random games and automata of the solver tests."""

from __future__ import annotations

from pathlib import Path

from hypothesis import strategies as st

from hrspec.formats.jsongame import load_game
from hrspec.games.arena import Arena
from hrspec.games.product import ProductGame
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.solver import automata as AU
from tests.solver import checker as CK


FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "games"
F_G = AU.dfa_eventually("g")
GF_SO = [AU.dba_gf("so")]


def door(name="door_gf"):
    """The door example of docs/design.md, from its JSON fixture."""
    return load_game(FIXTURES / f"{name}.json")


ATOMS = ("g", "a", "b", "e", "e1", "e2")


@st.composite
def arenas(draw, max_vertices=8, exits=True):
    n = draw(st.integers(2, max_vertices))
    owners = draw(st.lists(st.integers(0, 1), min_size=n, max_size=n))
    succs = [sorted(set(draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=3)))) for _ in range(n)]
    labels = [draw(st.frozensets(st.sampled_from(ATOMS), max_size=3)) for _ in range(n)]
    ex = frozenset(draw(st.sets(st.integers(1, n - 1), max_size=1))) if exits and n > 2 else frozenset()
    off = [0]
    tgt = []
    for s in succs:
        tgt.extend(s)
        off.append(len(tgt))
    arena = Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)
    return arena, ex


@st.composite
def tasks(draw):
    kind = draw(st.sampled_from(["F g", "seq", "random"]))
    if kind == "F g":
        return AU.dfa_eventually("g")
    if kind == "seq":
        return AU.dfa_sequence("a", "b")
    n = draw(st.integers(2, 3))
    letters = AU.all_letters(("a", "g"))
    table = [[draw(st.integers(0, n - 1)) for _ in letters] for _ in range(n)]
    acc = draw(st.sets(st.integers(1, n - 1), min_size=1))
    return AU.random_automaton(AU.DFA, ("a", "g"), n, table, acc, label="random DFA")


@st.composite
def assumptions(draw):
    kind = draw(st.sampled_from(["none", "GF e", "GF e1 & GF e2", "list", "random"]))
    if kind == "none":
        return None
    if kind == "GF e":
        return [AU.dba_gf("e")]
    if kind == "GF e1 & GF e2":
        return [AU.dba_gf2()]
    if kind == "list":
        return [AU.dba_gf("e1"), AU.dba_gf("e2")]
    n = draw(st.integers(2, 3))
    letters = AU.all_letters(("e",))
    table = [[draw(st.integers(0, n - 1)) for _ in letters] for _ in range(n)]
    acc = draw(st.sets(st.integers(0, n - 1), min_size=1))
    return [AU.random_automaton(AU.DBA, ("e",), n, table, acc, label="random DBA")]


PATROL = "G F a & G F b"


LTL_TASKS = (PATROL, "G F a & G F b & G F g", "G (a -> F b)", "G !b & G F g", "G F g", "G a")


def ltl_dba(text):
    return ltl_to_dba(parse_formula(text, logic="ltl"))


TRANSLATED = {text: ltl_dba(text) for text in LTL_TASKS}


@st.composite
def buchi_tasks(draw):
    kind = draw(st.sampled_from(["patrol", "patrol3", "response", "safe", "GF g", "ltl", "random"]))
    if kind == "patrol":
        return AU.dba_gf2("a", "b")
    if kind == "patrol3":
        return TRANSLATED["G F a & G F b & G F g"]
    if kind == "response":
        return AU.dba_response("a", "b")
    if kind == "safe":
        return AU.dba_safe_gf("b", "g")
    if kind == "GF g":
        return AU.dba_gf("g")
    if kind == "ltl":
        return TRANSLATED[draw(st.sampled_from(LTL_TASKS))]
    n = draw(st.integers(2, 3))
    letters = AU.all_letters(("a", "g"))
    table = [[draw(st.integers(0, n - 1)) for _ in letters] for _ in range(n)]
    acc = draw(st.sets(st.integers(0, n - 1), min_size=1))
    return AU.random_automaton(AU.DBA, ("a", "g"), n, table, acc, label="random DBA task")


@st.composite
def door_rings(draw):
    """Patrol-shaped games: a ring of rooms ``r_i`` (system), each left through a door
    ``d_i`` (environment: open ``o_i``, labelled ``e``, or stay closed), with an optional
    lock sink, a few random extra edges, owner flips and an exit — games where AA differs
    from plain winning far more often than on unstructured random graphs."""
    k = draw(st.integers(2, 3))
    owners, labels, succs = [], [], []
    rooms = draw(st.lists(st.sampled_from(["a", "b", "a", "b", "g", None]), min_size=k, max_size=k))
    for i in range(k):
        r, d, o = 3 * i, 3 * i + 1, 3 * i + 2
        owners += [0, 1, 0]
        labels += [frozenset([rooms[i]] if rooms[i] else []), frozenset(), frozenset({"e"})]
        succs += [[d], [o, r], [(3 * (i + 1)) % (3 * k), d]]
    n = 3 * k
    if draw(st.booleans()):
        owners.append(0)
        labels.append(frozenset())
        succs.append([n])
        succs[3 * draw(st.integers(0, k - 1))].append(n)
        n += 1
    for _ in range(draw(st.integers(0, 3))):
        succs[draw(st.integers(0, n - 1))].append(draw(st.integers(0, n - 1)))
    for v in draw(st.sets(st.integers(0, n - 1), max_size=2)):
        owners[v] = 1 - owners[v]
    ex = frozenset(draw(st.sets(st.integers(1, n - 1), max_size=1)))
    off, tgt = [0], []
    for out in succs:
        tgt.extend(sorted(set(out)))
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels), ex


def random_arena(rng, n_max=7, atoms=ATOMS):
    n = rng.randint(2, n_max)
    owners = [rng.randint(0, 1) for _ in range(n)]
    succs = [sorted({rng.randrange(n) for _ in range(rng.randint(1, 3))}) for _ in range(n)]
    labels = [frozenset(rng.sample(atoms, rng.randint(0, 2))) for _ in range(n)]
    off, tgt = [0], []
    for s in succs:
        tgt.extend(s)
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)


class Table:
    """A strategy of the checker's own making: ``(node, copy) -> vertex``."""

    def __init__(self, arena, dfa, dbas, val, choice):
        self.arena, self.dfa, self.dbas, self.val, self.choice = arena, dfa, dbas, val, choice

    def start(self, history):
        node = CK.start_node(self.arena, self.dfa, self.dbas, history[0])
        for w in history[1:]:
            node = CK.next_node(self.arena, self.dfa, self.dbas, node, w)
        return (node, 0)

    def advance(self, mem, w):
        node, c = mem
        n2 = CK.next_node(self.arena, self.dfa, self.dbas, node, w)
        flip = self.arena.owner[node[0]] == CK.ENV and self.val.v2[n2] < self.val.v2[node]
        return (n2, 1 if c or flip else 0)

    def choose(self, mem):
        return self.choice.get(mem)


def game_fields(g: ProductGame):
    a = g.arena
    return (a.owner, a.succ_offsets, a.succ_targets, a.pred_offsets, a.pred_sources, a.names,
            a.labels, g.base, g.task_state, g.assumption_states, g.counter, g.done, g.goal, g.tail,
            g.exits, g.initial, g.moves, g.read, g.source)


OPEN = frozenset({"e", "e1", "e2"})  # a letter that takes every assumption below to acceptance


LIVE_ASSUMPTIONS = ([AU.dba_gf("e")], [AU.dba_gf2()], [AU.dba_gf("e1"), AU.dba_gf("e2")])


def door_game(pick):
    """A random game with a door hub: rooms (random owners, successors, labels; rarely an
    ``e`` atom), a door ``D`` (environment) that opens (``O``, labelled with every ``e``
    atom) or stays closed (``C``); rooms often lead to the door; sometimes a lock sink a
    room can enter and an exit.  ``pick(lo, hi)`` draws an integer in [lo, hi]."""
    n = pick(2, 6)
    door, opened, closed = n, n + 1, n + 2
    owners = [pick(0, 1) for _ in range(n)] + [1, pick(0, 1), 1]
    labels = []
    for _ in range(n):
        lab = {a for a in ("g", "a", "b") if pick(0, 2) == 0}
        if pick(0, 5) == 0:
            lab.add(("e", "e1", "e2")[pick(0, 2)])
        labels.append(frozenset(lab))
    labels += [frozenset(), OPEN, frozenset()]
    succs = []
    for _ in range(n):
        out = {pick(0, n - 1) for _ in range(pick(1, 2))}
        if pick(0, 2) > 0:
            out.add(door)
        succs.append(out)
    succs.append({opened, closed})
    succs.append({pick(0, n - 1) for _ in range(pick(1, 2))})
    succs.append({pick(0, n - 1) for _ in range(pick(1, 2))})
    m = n + 3
    if pick(0, 2) == 0:  # a lock sink
        owners.append(pick(0, 1))
        labels.append(frozenset())
        succs.append({m})
        succs[pick(0, n - 1)].add(m)
        m += 1
    ex = frozenset([pick(1, m - 1)]) if pick(0, 2) == 0 else frozenset()
    off, tgt = [0], []
    for s in succs:
        tgt.extend(sorted(s))
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(m)], labels), ex


@st.composite
def door_games(draw):
    return door_game(lambda lo, hi: draw(st.integers(lo, hi)))


@st.composite
def histories(draw, arena, exits):
    """1-3 histories from vertex 0 or the last vertex: random walks that stop at exits."""
    out = set()
    for _ in range(draw(st.integers(1, 3))):
        v = draw(st.sampled_from([0, arena.num_vertices - 1]))
        h = [v]
        for _ in range(draw(st.integers(0, 6))):
            if v in exits:
                break
            succ = list(arena.successors(v))
            v = succ[draw(st.integers(0, len(succ) - 1))]
            h.append(v)
        out.add(tuple(h))
    return out


LABEL_ATOMS = ("g", "a", "b", "e", "f")


def random_labelled_arena(rng, n_max=6):
    """A random arena of 2..``n_max`` vertices, 1–3 successors each, every vertex labelled
    with up to two of :data:`LABEL_ATOMS`."""
    n = rng.randint(2, n_max)
    owners = [rng.randint(0, 1) for _ in range(n)]
    succs = [sorted(set(rng.randrange(n) for _ in range(rng.randint(1, 3)))) for _ in range(n)]
    labels = [frozenset(rng.sample(LABEL_ATOMS, rng.randint(0, 2))) for _ in range(n)]
    off, tgt = [0], []
    for s in succs:
        tgt.extend(s)
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)
