"""Docs that cannot rot: every ```sh and ```python block of docs/*.md and README.md runs.

Rules (also in docs/index.md, "Writing docs"):

* The blocks of one page run in order, in one fresh temporary directory (the current directory
  while they run), so a later block may use a file an earlier block wrote.
* A block is skipped when the line before its opening fence is ``<!-- no-test -->``.
* ``sh`` blocks: each line is a command. ``pip install ...`` lines are skipped; ``hrspec ...``
  lines run in-process through ``hrspec.cli.main(shlex.split(line))`` and must exit 0, or with
  the status written in a trailing ``# exit N`` comment; ``cat > FILE <<'EOF'`` … ``EOF`` writes
  FILE. Any other command is an error (mark the block ``<!-- no-test -->`` instead). Commands
  chained with ``&&`` run one after the other.
* ``python`` blocks are executed with ``exec`` in a fresh namespace.
* A ``text`` block that follows a tested ``sh`` block with only blank lines between is the output
  of that block's last command: its standard output and standard error, one after the other or
  interleaved line by line as a terminal shows them (:func:`output_matches`), compared after
  :func:`normalise` (times in seconds become ``N``, the hidden Graphviz counts as found,
  trailing blanks go); a line ``...`` stands for any number of lines. Mark sample output that
  cannot match ``<!-- no-test -->``.
* Graphviz is hidden (``shutil.which("dot")`` returns None) so that ``hrspec compile`` does not
  spend its time drawing; everything else behaves as documented.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
from pathlib import Path

import pytest

from hrspec.cli import main

ROOT = Path(__file__).resolve().parent.parent
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})\s*(?P<info>[^`\s]*)")
EXIT = re.compile(r"#\s*exit\s+(\d+)\s*$")
HEREDOC = re.compile(r"^cat\s*>\s*(\S+)\s*<<\s*'?(\w+)'?\s*$")


def code_blocks(text: str) -> list[tuple[int, str, str]]:
    """``(line, language, body)`` of every fenced block tagged sh or python, not marked
    ``<!-- no-test -->`` on the line before, and of every ``text`` block shown as the output of
    the tested sh block before it (language ``output``)."""
    return [(line, lang, body) for line, lang, body, _ in _blocks(text)]


def _blocks(text: str) -> list[tuple[int, str, str, int]]:
    """As :func:`code_blocks`, with the line after each block's closing fence."""
    lines = text.splitlines()
    out: list[tuple[int, str, str, int]] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, info = m["fence"], m["info"].lower()
        start = i
        body: list[str] = []
        i += 1
        while i < len(lines) and not lines[i].strip().startswith(fence):
            body.append(lines[i])
            i += 1
        i += 1
        skipped = start > 0 and lines[start - 1].strip() == "<!-- no-test -->"
        follows_sh = bool(out) and out[-1][1] == "sh" \
            and all(not s.strip() for s in lines[out[-1][3]:start])
        if info in ("sh", "python") and not skipped:
            out.append((start + 1, info, "\n".join(body) + "\n", i))
        elif info == "text" and not skipped and follows_sh:
            out.append((start + 1, "output", "\n".join(body) + "\n", i))
    return out


_SECONDS = re.compile(r"\b\d+(?:\.\d+)?(?= ?s\b)|(?<=seconds=)\d+(?:\.\d+)?")
# Graphviz is hidden while the docs run; the docs show what a user with Graphviz sees.
_NO_DOT = ("index.html no SVG (dot not found)", "index.html with SVG")


def normalise(text: str) -> list[str]:
    """The lines of a command's output with every time in seconds (``0.273 s``,
    ``seconds=0.0012``) as ``N``, the hidden Graphviz as found, and without trailing blanks or
    blank lines at the end."""
    lines = [_SECONDS.sub("N", line.replace(*_NO_DOT)).rstrip() for line in text.splitlines()]
    while lines and not lines[-1]:
        lines.pop()
    return lines


def _interleaves(shown: list[str], out: list[str], err: list[str]) -> bool:
    """Whether ``shown`` is ``out`` and ``err`` merged, each in its own order (a terminal shows
    standard error as it comes)."""
    can = [[False] * (len(err) + 1) for _ in range(len(out) + 1)]
    can[0][0] = True
    for i in range(len(out) + 1):
        for j in range(len(err) + 1):
            k = i + j - 1
            if (i, j) != (0, 0) and k < len(shown):
                can[i][j] = (i > 0 and can[i - 1][j] and out[i - 1] == shown[k]) \
                    or (j > 0 and can[i][j - 1] and err[j - 1] == shown[k])
    return len(shown) == len(out) + len(err) and can[len(out)][len(err)]


def output_matches(shown: str, out: str, err: str = "") -> bool:
    """Whether a command that printed ``out`` and ``err`` printed what the docs show: the two
    streams one after the other, where a line ``...`` matches any lines, or, without ``...``,
    the streams' lines interleaved."""
    lines = normalise(shown)
    pattern = "".join(r"(?:[^\n]*\n)*?" if line.strip() == "..." else re.escape(line) + r"\n"
                      for line in lines)
    real = "".join(line + "\n" for line in normalise(out) + normalise(err))
    if re.fullmatch(pattern, real) is not None:
        return True
    return all(line.strip() != "..." for line in lines) \
        and _interleaves(lines, normalise(out), normalise(err))


def run_shell(body: str, where: str, capsys) -> tuple[str, str] | None:
    """Run a tested sh block; the standard output and error of its last hrspec command."""
    last = None
    lines = body.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        i += 1
        if not line or line.startswith("#"):
            continue
        doc = HEREDOC.match(line)
        if doc:
            name, end = doc.groups()
            content = []
            while i < len(lines) and lines[i].strip() != end:
                content.append(lines[i])
                i += 1
            i += 1
            Path(name).write_text("\n".join(content) + "\n", encoding="utf-8")
            continue
        m = EXIT.search(line)
        expected = int(m.group(1)) if m else 0
        for command in line.split("&&"):
            words = shlex.split(command, comments=True)
            if not words:
                continue
            if words[:2] == ["pip", "install"]:
                continue
            if words[0] != "hrspec":
                raise AssertionError(f"{where}: only hrspec commands can run in a tested sh "
                                     f"block, not {command.strip()!r} (mark it <!-- no-test -->)")
            capsys.readouterr()
            try:
                status = main(words[1:])
            except SystemExit as exc:  # --help, --version and argparse errors
                status = exc.code if isinstance(exc.code, int) else 0 if exc.code is None else 2
            out, err = capsys.readouterr()
            assert status == expected, (f"{where}: {command.strip()!r} exited {status}, "
                                        f"expected {expected}\n{out}\n{err}")
            last = out, err
    return last


def _cases():
    for page in PAGES:
        if page.exists():
            yield pytest.param(page, id=page.relative_to(ROOT).as_posix())


@pytest.mark.parametrize("page", list(_cases()))
def test_page_code_blocks_run(page: Path, tmp_path, monkeypatch, capsys):
    real_which = shutil.which
    monkeypatch.setattr(shutil, "which",
                        lambda name, *a, **k: None if name == "dot" else real_which(name, *a, **k))
    monkeypatch.chdir(tmp_path)
    last = None
    for line, lang, body in code_blocks(page.read_text(encoding="utf-8")):
        where = f"{page.relative_to(ROOT)}:{line}"
        if lang == "sh":
            last = run_shell(body, where, capsys)
        elif lang == "output":
            assert last is not None, f"{where}: output shown after a block that ran no command"
            assert output_matches(body, *last), (
                f"{where}: the docs show\n{body}\nbut the command printed\n{last[0]}{last[1]}")
        else:
            code = compile(body, where, "exec")
            exec(code, {"__name__": "__docs__"})  # noqa: S102 - the docs' own examples


def test_collector_rules():
    text = "\n".join([
        "```sh", "hrspec check x.hrs  # exit 2", "```",
        "<!-- no-test -->", "```sh", "make all", "```",
        "```python", "x = 1", "```",
        "```text", "not code", "```",
        "````sh", "```", "hrspec --version", "````",
    ])
    blocks = code_blocks(text)
    assert [(lang, body) for _, lang, body in blocks] == [
        ("sh", "hrspec check x.hrs  # exit 2\n"), ("python", "x = 1\n"),
        ("sh", "```\nhrspec --version\n")]


def test_output_blocks_follow_a_tested_sh_block():
    text = "\n".join([
        "```sh", "hrspec run", "```", "", "```text", "shown", "```",
        "```sh", "hrspec run", "```", "words", "```text", "not output", "```",
        "```sh", "hrspec run", "```", "<!-- no-test -->", "```text", "sample", "```",
        "```python", "x = 1", "```", "```text", "not output", "```",
    ])
    assert [(lang, body) for _, lang, body in code_blocks(text)] == [
        ("sh", "hrspec run\n"), ("output", "shown\n"), ("sh", "hrspec run\n"),
        ("sh", "hrspec run\n"), ("python", "x = 1\n")]


def test_output_comparison_normalises_times_and_elides():
    real = "spec: 42 steps, 13 local solves, 0.273 s solving\nverdict: DONE  \nmonitors: ok\n\n"
    assert output_matches("spec: 42 steps, 13 local solves, 1.5 s solving\nverdict: DONE\n"
                          "monitors: ok\n", real)
    assert output_matches("spec: 42 steps, ...\n...\nmonitors: ok\n", real) is False
    assert output_matches("...\nmonitors: ok\n", real)
    assert output_matches("spec: 42 steps, 13 local solves, 0.273 s solving\n...\n", real)
    assert output_matches("  ...\nmonitors: ok\n", real)
    assert output_matches("a: seconds=0.5\nerror\nb: seconds=7\n", "a: seconds=0.1\nb: seconds=2\n",
                          "error\n")
    assert not output_matches("error\nb\na\n", "a\nb\n", "error\n")
    assert output_matches("x\nerror\n...\n", "x\ny\n", "error\n") is False
    assert output_matches("wrote 3 files, index.html with SVG\n",
                          "wrote 3 files, index.html no SVG (dot not found)\n")
    assert not output_matches("spec: 43 steps, 13 local solves, 0.273 s solving\n...\n", real)
    assert not output_matches("verdict: DONE\n", real)


def test_every_page_has_been_collected():
    names = {p.name for p in PAGES}
    assert {"tutorial.md", "index.md", "cli.md", "dsl.md", "semantics.md", "api.md", "design.md",
            "README.md"} <= names
    assert os.path.exists(ROOT / "mkdocs.yml")


def test_cli_reference_is_generated_from_the_parser():
    import importlib.util

    spec = importlib.util.spec_from_file_location("gen_cli_docs", ROOT / "scripts" / "gen_cli_docs.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    committed = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert committed == gen.render(), "docs/cli.md is stale: run python scripts/gen_cli_docs.py"


def test_example_notebook_is_nbformat4_and_its_cells_run(tmp_path, monkeypatch):
    import json

    nb = json.loads((ROOT / "examples" / "tutorial.ipynb").read_text(encoding="utf-8"))
    assert nb["nbformat"] == 4 and isinstance(nb["cells"], list)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__notebook__"}
    for i, cell in enumerate(nb["cells"]):
        assert cell["cell_type"] in ("markdown", "code") and "source" in cell
        if cell["cell_type"] == "code":
            exec(compile("".join(cell["source"]), f"tutorial.ipynb[{i}]", "exec"), namespace)


# The team's notes outside the repository, spelt in pieces so that this file does not name them.
_OUTSIDE = re.compile("|".join([
    re.escape("DESIGN" + ".md"), re.escape("DSL" + ".md"), re.escape("ASSUME-" + "ADMISSIBLE"),
    r"(?<![A-Za-z])bench" + "/ltlf", re.escape("/work" + "/shared"), re.escape("../" + "shared"),
    r"""["']\.\.["']\s*/\s*["']shared["']""",
]))
_TEXT_SUFFIXES = {".py", ".md", ".toml", ".yml", ".yaml", ".txt", ".cfg", ".ini", ".hrs", ".lark",
                  ".json", ".ipynb", ".sh", ".ltlf", ".html", ".svg", ""}


def _repository_files() -> list[Path]:
    skip = {".git", ".hypothesis", ".pytest_cache", "__pycache__", "site", "build", "dist",
            ".benchmarks"}
    out = []
    for path in sorted(ROOT.rglob("*")):
        rel = path.relative_to(ROOT)
        if any(part in skip or part.endswith(".egg-info") for part in rel.parts):
            continue
        if path.is_file() and path.suffix in _TEXT_SUFFIXES and path.stat().st_size < 5_000_000:
            out.append(path)
    return out


def test_no_file_names_files_outside_the_repository():
    hits = []
    for path in _repository_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for n, line in enumerate(text.splitlines(), 1):
            if _OUTSIDE.search(line):
                hits.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()[:100]}")
    assert not hits, "files outside the repository are named:\n" + "\n".join(hits)


def test_outside_file_pattern_catches_what_it_should():
    for bad in ("see DESIG" "N.md §2", "DS" "L.md", "ASSUME-ADMIS" "SIBLE.md", "in ben" "ch/ltlf/",
                "/wor" "k/shared/paper", '"..' '" / "shared"'):
        assert _OUTSIDE.search(bad), bad
    for good in ("docs/design.md", "docs/dsl.md", "benchmarks/ltlf/families", "shared strategies"):
        assert not _OUTSIDE.search(good), good
