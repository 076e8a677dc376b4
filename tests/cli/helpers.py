"""What the command-line tests share: writing a spec file and running ``hrspec`` in-process."""

from __future__ import annotations

from pathlib import Path

from hrspec.cli import main


def write(tmp_path: Path, text: str, name: str = "s.hrs") -> str:
    """Write ``text`` to ``tmp_path/name``; its path as a string."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def run_cli(capsys, *argv: str) -> tuple[int, list[str], str]:
    """``(exit status, stdout lines, stderr)`` of ``hrspec ARGV``."""
    status = main(list(argv))
    out = capsys.readouterr()
    return status, out.out.splitlines(), out.err
