"""Suite-wide options: the ``slow`` marker and the hypothesis example budgets.

``pytest`` (the default run, also CI's) keeps every property but spends less on each:

* a hypothesis test runs 30 % of its examples (:data:`DEFAULT_FRACTION`), one marked
  ``@pytest.mark.slow`` a tenth (:data:`SLOW_FRACTION`); never fewer than
  :data:`MIN_EXAMPLES` (nor more than it asks for);
* any other test marked ``slow`` is skipped, and so is every test marked ``compiles`` (it
  needs numba kernels compiled, which takes tens of seconds of CPU in a fresh checkout).

``pytest --runslow`` (or ``HRSPEC_RUNSLOW=1``, or ``HYPOTHESIS_PROFILE=ci``) runs every test with
its full budget. The hypothesis profile ``ci`` also prints the reproduction blob of a failure.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import settings

pytest_plugins = ["pytester"]  # tests/test_suite_options.py runs the suite's options on toy tests

#: Share of its examples a hypothesis test runs by default.
DEFAULT_FRACTION = 0.3
#: Share of its examples a hypothesis test marked slow runs by default.
SLOW_FRACTION = 0.1
#: Fewest examples a hypothesis test runs by default (unless it asks for fewer).
MIN_EXAMPLES = 10

settings.register_profile("ci", print_blob=True)
if os.environ.get("HYPOTHESIS_PROFILE"):
    settings.load_profile(os.environ["HYPOTHESIS_PROFILE"])


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", default=False,
                     help="run the tests marked slow, hypothesis tests with all their examples")


def _run_slow(config: pytest.Config) -> bool:
    return (config.getoption("--runslow") or os.environ.get("HRSPEC_RUNSLOW") == "1"
            or os.environ.get("HYPOTHESIS_PROFILE") == "ci")


def budget(max_examples: int, slow: bool) -> int:
    """The examples a hypothesis test asking for ``max_examples`` runs by default."""
    share = SLOW_FRACTION if slow else DEFAULT_FRACTION
    return min(max_examples, max(MIN_EXAMPLES, round(max_examples * share)))


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if _run_slow(config):
        return
    skip = pytest.mark.skip(reason="slow: run with pytest --runslow")
    cut: set[int] = set()
    for item in items:
        if item.get_closest_marker("compiles") is not None:
            item.add_marker(pytest.mark.skip(reason="compiles kernels: run with pytest --runslow"))
            continue
        slow = item.get_closest_marker("slow") is not None
        test = getattr(getattr(item, "obj", None), "__func__", getattr(item, "obj", None))
        if not getattr(test, "is_hypothesis_test", False):
            if slow:
                item.add_marker(skip)
        elif id(test) not in cut:  # one function may stand behind several parametrized items
            cut.add(id(test))
            full = getattr(test, "_hypothesis_internal_use_settings", None) or settings.default
            test._hypothesis_internal_use_settings = settings(
                full, max_examples=budget(full.max_examples, slow))
