"""hrspec.imports.module_hidden: a module hidden inside the block only."""

from __future__ import annotations

import importlib
import sys

import pytest

from hrspec.imports import module_hidden


def test_an_installed_module_is_hidden_inside_the_block_and_imports_after_it():
    sys.modules.pop("colorsys", None)
    with module_hidden("colorsys"):
        with pytest.raises(ImportError):
            importlib.import_module("colorsys")
    assert "colorsys" not in sys.modules
    assert importlib.import_module("colorsys").rgb_to_hsv(1, 0, 0)[1] == 1.0


def test_an_imported_module_stays_and_an_error_still_restores():
    import json

    with module_hidden("json"):
        assert importlib.import_module("json") is json
    sys.modules.pop("colorsys", None)
    with pytest.raises(RuntimeError), module_hidden("colorsys"):
        raise RuntimeError
    assert importlib.import_module("colorsys").rgb_to_hsv(1, 0, 0)[1] == 1.0
