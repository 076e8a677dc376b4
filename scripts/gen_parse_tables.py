"""Generate the parsers' tables from the package's ``.lark`` grammars.

    python scripts/gen_parse_tables.py            # rewrite hrspec/grammar/_tables_*.py
    python scripts/gen_parse_tables.py --check    # exit 1 if a generated file is stale

The grammars (``hrspec/grammar/formula.lark``, ``formula_lydia.lark``, ``hrs.lark``) stay the
reference. This script lets lark build their LALR parsers (``parser="lalr"``, the contextual
lexer, positions kept) and writes what :mod:`hrspec.grammar._lalr` needs to parse exactly as
they do without importing lark: the parse table, the terminal patterns in lark's matching
order per parser state, lark's keyword folding (``unless``), and how each rule shapes the
tree. States are renumbered breadth-first from the start state, so the output does not depend
on hash order. ``tests/grammar/test_parse_tables.py`` compares the committed files with
:func:`render` and the two parsers on generated texts.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from collections import deque
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
GRAMMARS = ("formula", "formula_lydia", "hrs")
MAX_GROUPS = 100  # Python's re limit on named groups in one pattern


def target(name: str) -> Path:
    """The generated module of grammar ``name``."""
    return ROOT / "hrspec" / "grammar" / f"_tables_{name}.py"


def _states(table: Any) -> list[int]:
    """lark's state ids in breadth-first order from the start state (keys sorted)."""
    from lark.parsers.lalr_analysis import Shift

    start = table.start_states["start"]
    order, seen, todo = [], {start}, deque([start])
    while todo:
        s = todo.popleft()
        order.append(s)
        for key in sorted(table.states[s]):
            action, arg = table.states[s][key]
            if action is Shift and arg not in seen:
                seen.add(arg)
                todo.append(arg)
    return order


def _lexer_data(lexer: Any) -> tuple[tuple[str, ...], dict[str, dict[str, str]], tuple[str, ...]]:
    """``(terminal names in match order, unless folding, allowed terminals)`` of a lark
    BasicLexer, as its scanner uses them."""
    from lark.lexer import PatternStr, UnlessCallback

    scanner = lexer.scanner
    unless: dict[str, dict[str, str]] = {}
    for name in sorted(lexer.callback):
        callback = lexer.callback[name]
        if not isinstance(callback, UnlessCallback) or name in lexer.ignore_types:
            raise SystemExit(f"unsupported lexer callback on {name}")
        folded = {}
        for t in callback.scanner.terminals:
            if not isinstance(t.pattern, PatternStr) or t.pattern.flags:
                raise SystemExit(f"unsupported keyword folding of {t.name} into {name}")
            folded.setdefault(t.pattern.value, t.name)
        unless[name] = folded
    names = tuple(t.name for t in scanner.terminals)
    if len(names) >= MAX_GROUPS:
        raise SystemExit("too many terminals for one pattern")
    allowed = tuple(sorted(scanner.allowed_types - lexer.ignore_types)) or ("<END-OF-FILE>",)
    return names, unless, allowed


def _rule_data(rule: Any) -> tuple[str, str, bool, int, tuple[tuple[int, bool], ...] | None]:
    """``(origin, tree name, expand single child, size, kept children)`` of a lark rule, as
    lark's tree builder shapes it (``None``: every child kept as it is)."""
    opts = rule.options
    keep = []
    for i, sym in enumerate(rule.expansion):
        if opts.keep_all_tokens or not (sym.is_term and sym.filter_out):
            keep.append((i, not sym.is_term and sym.name.startswith("_")))
    identity = len(keep) == len(rule.expansion) and not any(e for _, e in keep)
    name = str(rule.alias or rule.origin.name)
    if not rule.expansion:
        raise SystemExit(f"empty rule {name} is not supported")
    return (str(rule.origin.name), name, bool(opts.expand1 and not rule.alias), len(rule.expansion),
            None if identity else tuple(keep))


def tables(name: str) -> dict[str, Any]:
    """The tables of grammar ``name``, from lark."""
    from lark.parsers.lalr_analysis import Shift

    from hrspec.grammar._load import grammar_text, lalr

    parser = lalr(name)
    if parser.options.regex or parser.options.g_regex_flags:
        raise SystemExit("the regex module and global regex flags are not supported")
    frontend = parser.parser
    table = frontend.parser._parse_table
    order = _states(table)
    number = {s: i for i, s in enumerate(order)}
    rules = sorted({arg for s in order for action, arg in table.states[s].values()
                    if action is not Shift}, key=lambda r: (r.origin.name, str(r.expansion),
                                                            str(r.alias)))
    rule_number = {r: i for i, r in enumerate(rules)}
    actions, gotos = [], []
    for s in order:
        act, goto = {}, {}
        for key in sorted(table.states[s]):
            action, arg = table.states[s][key]
            if key.isupper():
                act[str(key)] = number[arg] if action is Shift else -1 - rule_number[arg]
            else:
                goto[str(key)] = number[arg]
        actions.append(act)
        gotos.append(goto)
    contextual = frontend.lexer
    lexers: list[Any] = []
    state_lexer = []
    for s in order:
        data = _lexer_data(contextual.lexers[s])
        if data not in lexers:
            lexers.append(data)
        state_lexer.append(lexers.index(data))
    root = _lexer_data(contextual.root_lexer)
    if root not in lexers:
        lexers.append(root)
    terms = {t.name: t for t in contextual.root_lexer.terminals}
    return {
        "SOURCE_SHA256": hashlib.sha256(grammar_text(name).encode()).hexdigest(),
        "PATTERNS": {n: terms[n].pattern.to_regexp() for n in sorted(terms)},
        "IGNORE": tuple(sorted(contextual.root_lexer.ignore_types)),
        "NEWLINE": tuple(sorted(contextual.root_lexer.newline_types)),
        "LEXERS": tuple(lexers),
        "ROOT_LEXER": lexers.index(root),
        "STATE_LEXER": tuple(state_lexer),
        "ACTIONS": tuple(actions),
        "GOTO": tuple(gotos),
        "RULES": tuple(_rule_data(r) for r in rules),
        "START": number[table.start_states["start"]],
        "END": number[table.end_states["start"]],
    }


_TYPES = {
    "SOURCE_SHA256": "str",
    "PATTERNS": "dict[str, str]",
    "IGNORE": "tuple[str, ...]",
    "NEWLINE": "tuple[str, ...]",
    "LEXERS": "tuple[tuple[tuple[str, ...], dict[str, dict[str, str]], tuple[str, ...]], ...]",
    "ROOT_LEXER": "int",
    "STATE_LEXER": "tuple[int, ...]",
    "ACTIONS": "tuple[dict[str, int], ...]",
    "GOTO": "tuple[dict[str, int], ...]",
    "RULES": "tuple[tuple[str, str, bool, int, tuple[tuple[int, bool], ...] | None], ...]",
    "START": "int",
    "END": "int",
}


def _lines(value: Any) -> list[str]:
    """``value`` as Python source: a tuple or dict of several items one item a line."""
    if isinstance(value, tuple) and len(value) > 1 and not all(
            isinstance(v, (str, int)) for v in value):
        return ["("] + [f"    {v!r}," for v in value] + [")"]
    if isinstance(value, dict) and len(value) > 1:
        return ["{"] + [f"    {k!r}: {v!r}," for k, v in value.items()] + ["}"]
    return [repr(value)]


def render(name: str) -> str:
    """The text of the generated module of grammar ``name``."""
    sys.path.insert(0, str(ROOT))
    data = tables(name)
    out = [f'"""LALR tables of hrspec/grammar/{name}.lark for :mod:`hrspec.grammar._lalr`.',
           "", "Generated by scripts/gen_parse_tables.py from lark's parser of the grammar; do "
           "not edit.", '"""', "", "from __future__ import annotations", ""]
    for key, value in data.items():
        body = _lines(value)
        out.append(f"{key}: {_TYPES[key]} = {body[0]}")
        out.extend(body[1:])
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a generated file is stale")
    args = ap.parse_args(argv)
    stale = []
    for name in GRAMMARS:
        text, path = render(name), target(name)
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(path.name)
        else:
            path.write_text(text, encoding="utf-8")
    if stale:
        print(f"stale: {', '.join(stale)}; run python scripts/gen_parse_tables.py",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
