"""Documented input limits: formula size, depth and atoms; bounded reading; byte-order marks.

The numbers are the documented ones (docs/syntax.md, "Limits"), written out here so that a
change of a limit is a visible change of the tests too.
"""

from __future__ import annotations

import io
import os
import threading

import pytest

from hrspec.cli import main
from hrspec.errors import SpecError, SpecSyntaxError
from hrspec.grammar.formula import parse_formula

DEPTH, ATOMS, SIZE, CHARS = 256, 512, 4096, 65_536
MIB16 = 16 * 1024 * 1024


def _nest(op: str, n: int) -> str:
    """``op(op(...a...))`` with ``n`` operators: depth n + 1."""
    return f"{op}(" * n + "a" + ")" * n


def _fails(text: str, name: str, **kw) -> SpecSyntaxError:
    with pytest.raises(SpecSyntaxError) as exc:
        parse_formula(text, **kw)
    assert f"hrspec.limits.{name}" in exc.value.message
    return exc.value


# ------------------------------------------------------------------ formula limits

@pytest.mark.parametrize("op", ["F", "G", "X[!]", "!", "WX"])
def test_depth_limit_is_exact(op):
    assert parse_formula(_nest(op, DEPTH - 1)) is not None
    err = _fails(_nest(op, DEPTH), "MAX_FORMULA_DEPTH")
    assert f"deeper than {DEPTH} levels" in err.message
    assert err.line == 1 and err.column == 1  # the outermost operator is the 257th level


def test_depth_counts_binary_chains_and_not_parentheses():
    assert parse_formula("(" * 10_000 + "a" + ")" * 10_000) is parse_formula("a")
    right = " U ".join(["a"] * DEPTH)          # a U (a U (... a)): depth 256
    assert parse_formula(right) is not None
    _fails(" U ".join(["a"] * (DEPTH + 1)), "MAX_FORMULA_DEPTH")
    flat = " & ".join(f"p{i}" for i in range(ATOMS))   # one level, however long
    assert parse_formula(flat) is not None


def test_atom_limit_names_the_first_atom_over_it():
    names = [f"p{i}" for i in range(ATOMS + 1)]
    assert parse_formula(" | ".join(names[:ATOMS])) is not None
    text = " | ".join(names)
    err = _fails(text, "MAX_FORMULA_ATOMS", source="f.ltlf", line=3, column=5)
    assert err.source == "f.ltlf" and err.line == 3
    assert err.column == 5 + text.index(names[-1])
    assert f"more than {ATOMS} distinct atoms" in err.message


def test_repeated_atoms_count_once():
    assert parse_formula(" & ".join(["F a", "G b"] * 5000)) is not None


def test_size_limit():
    pairs = [(i % 97, (i * 31 + 7) % 89) for i in range(SIZE + 200)]
    text = " & ".join(f"(p{a} U q{b})" for a, b in dict.fromkeys(pairs))
    assert len(text) < CHARS
    _fails(text, "MAX_FORMULA_SIZE")


def test_char_limit():
    ok = " & ".join(["a"] * ((CHARS - 1) // 4)) + " & a"
    assert len(ok) <= CHARS
    assert parse_formula(ok).op.name == "AND"
    err = _fails("a" + " " * CHARS, "MAX_FORMULA_CHARS")
    assert err.column == CHARS + 1


def test_issue_inputs_fail_with_the_limit():
    err = _fails(_nest("F", 10_000), "MAX_FORMULA_DEPTH")
    assert err.line == 1
    _fails("&".join(f"a{i}" for i in range(10_000)), "MAX_FORMULA_ATOMS")
    _fails(" & ".join(f"p{i}" for i in range(10_000)), "MAX_FORMULA_CHARS")


@pytest.mark.parametrize("command", ["ltlf2dfa", "ltl2dba"])
def test_cli_reports_the_limit(command, capsys):
    assert main([command, "-f", _nest("F", 10_000)]) == 2
    err = capsys.readouterr().err
    assert "MAX_FORMULA_DEPTH" in err and "Traceback" not in err


def test_spec_formula_over_the_limit_is_a_positioned_error():
    from hrspec.world import load_spec, reference_spec_text

    text = reference_spec_text()
    at = text.index("task building")
    line = text.count("\n", 0, at) + 1
    text = text[:at] + f"task f1: {_nest('F', DEPTH)}\n" + text[at:]
    with pytest.raises(SpecError) as exc:
        load_spec(text, "deep.hrs")
    (err,) = [e for e in exc.value.errors if "MAX_FORMULA_DEPTH" in e.message]
    assert (err.source, err.line, err.column) == ("deep.hrs", line, len("task f1: ") + 1)


# ------------------------------------------------------------------ bounded reading

def test_dev_zero_is_refused(capsys):
    assert main(["check", "/dev/zero"]) == 2
    assert main(["ltlf2dfa", "-F", "/dev/zero"]) == 2
    err = capsys.readouterr().err
    assert err.count("MAX_INPUT_BYTES") == 2 and "16 MiB" in err


def test_read_input_limit_on_files_and_fifos(tmp_path):
    from hrspec.errors import InputError
    from hrspec.limits import MAX_INPUT_BYTES, read_input

    assert MAX_INPUT_BYTES == MIB16
    f = tmp_path / "big"
    f.write_bytes(b"a" * 101)
    assert read_input(f, limit=101) == "a" * 101
    with pytest.raises(InputError, match="MAX_INPUT_BYTES"):
        read_input(f, limit=100)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)

    def endless_writer():
        try:
            with open(fifo, "wb") as out:
                while True:
                    out.write(b"x" * 65536)
        except OSError:  # the reader closed the FIFO
            pass

    writer = threading.Thread(target=endless_writer, daemon=True)
    writer.start()
    with pytest.raises(InputError, match="MAX_INPUT_BYTES"):
        read_input(fifo, limit=1 << 20)
    writer.join(10)


class _EndlessBytes(io.RawIOBase):
    def readable(self):
        return True

    def readinto(self, b):
        b[:] = b"\0" * len(b)
        return len(b)


def test_stdin_is_bounded(monkeypatch, capsys):
    stream = io.TextIOWrapper(io.BufferedReader(_EndlessBytes()), encoding="utf-8")
    monkeypatch.setattr("sys.stdin", stream)
    from hrspec.errors import InputError
    from hrspec.limits import read_input

    with pytest.raises(InputError, match="MAX_INPUT_BYTES"):
        read_input("-")
    assert main(["ltlf2dfa", "-F", "-"]) == 2
    assert "MAX_FORMULA_CHARS" in capsys.readouterr().err


def test_not_utf8_names_the_line(tmp_path, capsys):
    f = tmp_path / "bad.hrs"
    f.write_bytes(b"spec x\n\n\xff\n")
    assert main(["check", str(f)]) == 2
    assert f"{f}:3:" in capsys.readouterr().err


# ------------------------------------------------------------------ byte-order marks

def test_spec_with_bom_is_read(tmp_path, capsys):
    from hrspec.world import load_spec, load_spec_file, reference_spec_text

    text = reference_spec_text()
    f = tmp_path / "bom.hrs"
    f.write_bytes(b"\xef\xbb\xbf" + text.encode("utf-8"))
    assert load_spec_file(f).summary() == load_spec(text, str(f)).summary()
    assert load_spec("\ufeff" + text, "x.hrs").summary() == load_spec(text, "x.hrs").summary()
    assert main(["check", "-q", str(f)]) == 0
    crlf = tmp_path / "bomcrlf.hrs"
    crlf.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode("utf-8"))
    assert load_spec_file(crlf).summary() == load_spec(text, str(crlf)).summary()


def test_formula_file_with_bom(tmp_path, capsys):
    f = tmp_path / "f.ltlf"
    f.write_bytes(b"\xef\xbb\xbfF a\r\nG b\r\n")
    assert main(["ltlf2dfa", "-F", str(f), "-o", "stats"]) == 0
    out = capsys.readouterr().out
    assert f"{f}:1: " in out and f"{f}:2: " in out
    assert parse_formula("\ufeffF a") is parse_formula("F a")
