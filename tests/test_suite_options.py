"""The suite's own options (tests/conftest.py): what ``pytest`` and ``pytest --runslow`` run."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import FAST_MIN_EXAMPLES, fast_budget

TOY = '''
import pytest
from hypothesis import given, settings, strategies as st

CALLS = {"big": 0, "small": 0}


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
    print("COUNTS", CALLS["big"], CALLS["small"])
'''


def test_fast_budget_is_a_tenth_with_a_floor():
    assert fast_budget(1000) == 100 and fast_budget(300) == 30
    assert fast_budget(60) == FAST_MIN_EXAMPLES and fast_budget(4) == 4


@pytest.mark.parametrize("args, counts, outcome", [
    ((), "COUNTS 30 4", {"passed": 3, "skipped": 1}),
    (("--runslow",), "COUNTS 300 4", {"passed": 4}),
])
def test_default_run_cuts_slow_hypothesis_tests_and_skips_other_slow_ones(pytester, monkeypatch,
                                                                         args, counts, outcome):
    monkeypatch.delenv("HRSPEC_RUNSLOW", raising=False)
    monkeypatch.delenv("HYPOTHESIS_PROFILE", raising=False)
    pytester.makeconftest((Path(__file__).parent / "conftest.py").read_text(encoding="utf-8"))
    pytester.makepyfile(test_toy=TOY)
    result = pytester.runpytest_inprocess("-s", "-p", "no:cacheprovider", *args)
    result.assert_outcomes(**outcome)
    result.stdout.fnmatch_lines([f"*{counts}*"])
