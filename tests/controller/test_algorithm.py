"""Algorithm 1 on a corridor with hand-written local strategies (plumbing of def:F)."""

from dataclasses import dataclass

from hrspec.controller.algorithm import Controller
from hrspec.hierarchy.plays import ExplicitLayering, local_projected_plays

# Layer 0: cells 0..5; layer 1 (top): rooms cell // 2. The environment state is a set of
# blocked cells (only cell 3 can be blocked).
LAYERING = ExplicitLayering(
    alpha_s_maps=(lambda y: y // 2,),
    alpha_e_maps=(lambda x, y: frozenset(),),
    restrict_maps=(lambda nu, x: frozenset(c for c in x if c // 2 == nu),),
)


@dataclass
class Toward:
    """Layer 0 in room ``context``: walk to the first cell of ``target`` (an exit, then block)."""

    context: int
    target: int | None
    realizable: bool = True
    reason: str = ""

    def won(self, history):
        return True  # the cell layer has no task of its own

    def move(self, history, x_new, step, prefer=None):
        y = history[-1][1]
        if self.target is None or y // 2 != self.context:
            return None  # h^0 has nothing to do; exits are sinks
        step = 1 if self.target > self.context else -1
        nxt = y + step
        return None if nxt in x_new else nxt


@dataclass
class TopReach:
    """Layer 1: go from room to room up to room ``goal``."""

    goal: int
    realizable: bool = True
    reason: str = ""

    def won(self, history):
        return history[-1][1] == self.goal

    def move(self, history, x_new, step, prefer=None):
        r = history[-1][1]
        return None if r == self.goal else r + 1


class Problem:
    layering = LAYERING

    def __init__(self, goal=2):
        self.initial = (frozenset(), 0)
        self.goal = goal
        self.calls = []

    def strategy(self, layer, context, target, start=None):
        self.calls.append((layer, context, target))
        if layer == 1:
            return TopReach(self.goal)
        return Toward(context, target)


def run(problem, envs):
    ctl = Controller(problem)
    records = []
    for x in envs:
        if ctl.finished:
            break
        records.append(ctl.step(x))
    return ctl, records


def test_reaches_goal_room_and_reports_done():
    problem = Problem()
    ctl, records = run(problem, [frozenset()] * 20)
    assert ctl.finished == "DONE"
    assert [y for _, y in ctl.play] == [0, 1, 2, 3, 4]
    # re-solves only on context or target changes, and each key once per visit
    assert problem.calls[0] == (1, None, None)
    assert (0, 0, 1) in problem.calls and (0, 1, 2) in problem.calls and (0, 2, None) in problem.calls


def test_blocked_cell_makes_lower_layer_stuck_with_layer_and_context():
    problem = Problem()
    blocked = frozenset({3})
    ctl, records = run(problem, [blocked] * 20)
    assert ctl.finished == "STUCK"
    layer, context, *_ = ctl.stuck_at
    assert (layer, context) == (0, 1)
    assert [y for _, y in ctl.play] == [0, 1, 2]


def test_waiting_for_a_cell_to_clear_keeps_going():
    problem = Problem()
    # Toward blocks (None) while cell 3 is blocked: that is GotStuck in def:F, so only a
    # clear path finishes. Here the block is lifted before the robot arrives.
    envs = [frozenset({3}), frozenset(), frozenset(), frozenset(), frozenset(), frozenset()]
    ctl, _ = run(problem, envs + [frozenset()] * 10)
    assert ctl.finished == "DONE"


def test_histories_match_recomputed_local_projected_plays():
    problem = Problem()
    ctl, _ = run(problem, [frozenset()] * 3)
    pieces = local_projected_plays(LAYERING, ctl.play, 0, own_first=True)
    context, last = pieces[-1]
    assert context == ctl.layers[0].context
    assert last == ctl.layers[0].history
    top_context, top_play = local_projected_plays(LAYERING, ctl.play, 1)[-1]
    assert top_play == ctl.layers[1].history
