"""The suite's own options (tests/conftest.py): what ``pytest`` and ``pytest --runslow`` run."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import MIN_EXAMPLES, budget

TOY = '''
import pytest
from hypothesis import given, settings, strategies as st

CALLS = {"big": 0, "small": 0, "plain": 0}


@settings(max_examples=100, database=None)
@given(st.integers())
def test_unmarked(n):
    CALLS["plain"] += 1


@pytest.mark.slow
@settings(max_examples=300, database=None)
@given(st.integers())
def test_big(n):
    CALLS["big"] += 1


@pytest.mark.slow
@settings(max_examples=4, database=None)
@given(st.integers())
def test_small(n):
    CALLS["small"] += 1


@pytest.mark.slow
def test_plain():
    pass


def test_zz_counts(request):
    print("COUNTS", CALLS["big"], CALLS["small"], CALLS["plain"])
'''


def test_budget_is_a_share_with_a_floor():
    assert budget(1000, slow=True) == 100 and budget(300, slow=True) == 30
    assert budget(60, slow=True) == MIN_EXAMPLES and budget(4, slow=True) == 4
    assert budget(300, slow=False) == 90 and budget(15, slow=False) == MIN_EXAMPLES


@pytest.mark.parametrize("args, counts, outcome", [
    ((), "COUNTS 30 4 30", {"passed": 4, "skipped": 1}),
    (("--runslow",), "COUNTS 300 4 100", {"passed": 5}),
])
def test_default_run_cuts_hypothesis_budgets_and_skips_other_slow_tests(pytester, monkeypatch,
                                                                        args, counts, outcome):
    monkeypatch.delenv("HRSPEC_RUNSLOW", raising=False)
    monkeypatch.delenv("HYPOTHESIS_PROFILE", raising=False)
    pytester.makeconftest((Path(__file__).parent / "conftest.py").read_text(encoding="utf-8"))
    pytester.makepyfile(test_toy=TOY)
    result = pytester.runpytest_inprocess("-s", "-p", "no:cacheprovider", *args)
    result.assert_outcomes(**outcome)
    result.stdout.fnmatch_lines([f"*{counts}*"])
