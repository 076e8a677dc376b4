"""hrspec.memo.IdentityMemo: answers only for the very same owners, the least recently used
dropped first."""

from __future__ import annotations

from hrspec.memo import MISSING, IdentityMemo


class Thing:
    pass


def test_an_answer_is_found_only_for_the_same_owners():
    a, b = Thing(), Thing()
    memo = IdentityMemo(4)
    memo.put((id(a), 1), (a,), "answer")
    assert memo.get((id(a), 1), (a,)) == "answer"
    assert memo.get((id(a), 1), (b,)) is MISSING  # the same key, another object
    assert memo.get((id(a), 1), (a, b)) is MISSING
    assert memo.get((id(a), 2), (a,)) is MISSING
    memo.put((id(a), 1), (a,), None)  # None is an answer too
    assert memo.get((id(a), 1), (a,)) is None


def test_the_least_recently_used_goes_first_and_clear_forgets_all():
    things = [Thing() for _ in range(4)]
    memo = IdentityMemo(3)
    for i, t in enumerate(things[:3]):
        memo.put(id(t), (t,), i)
    assert memo.get(id(things[0]), (things[0],)) == 0  # now the most recently used
    memo.put(id(things[3]), (things[3],), 3)
    assert len(memo) == 3
    assert memo.get(id(things[1]), (things[1],)) is MISSING
    assert [memo.get(id(t), (t,)) for t in (things[0], things[2], things[3])] == [0, 2, 3]
    memo.clear()
    assert len(memo) == 0 and memo.get(id(things[0]), (things[0],)) is MISSING
