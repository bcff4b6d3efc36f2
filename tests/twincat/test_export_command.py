"""`ttb export twincat OUTDIR`: the command, its options, and nothing POSIX-only."""
from __future__ import annotations

import argparse
import ast
from pathlib import Path

import pytest

from tools import cli
from tools.twincat import ExportError, commands
from tools.twincat.gvl import load_links

TWINCAT_PACKAGE = Path(commands.__file__).parent
POSIX_ONLY_MODULES = {"fcntl", "grp", "posix", "pty", "pwd", "resource", "termios", "tty"}


def _run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="ttb")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_the_command_module_is_registered_with_the_cli():
    assert "tools.twincat.commands" in cli.COMMAND_MODULES


def test_export_twincat_writes_the_project_and_says_what(tmp_path, capsys):
    assert _run(["export", "twincat", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "TtbBeltControl.plcproj" in out and "POUs" in out and "TwinCAT libraries needed:" in out
    assert (tmp_path / "TtbBeltControl" / "TtbBeltControl.plcproj").is_file()
    assert (tmp_path / "TtbBeltControl_PLCopen.xml").is_file()


def test_export_twincat_check_verifies_what_it_wrote(tmp_path, capsys, blark_found, tc6_xsd):
    # blark_found and tc6_xsd have filled the checks' cache: the same files parse from it
    assert _run(["export", "twincat", str(tmp_path), "--check", "--name", "TtbBeltControl"]) == 0
    assert "PLCopen valid against TC6" in capsys.readouterr().out


def test_a_links_file_adds_tclinkto_and_names_unknown_signals(tmp_path):
    links = tmp_path / "links.toml"
    links.write_text('[links]\nPosExtRaw = "TIID^Term 2 (EL5001)^Channel 1^Value"\n', encoding="utf-8")
    assert load_links(links) == {"PosExtRaw": "TIID^Term 2 (EL5001)^Channel 1^Value"}
    assert _run(["export", "twincat", str(tmp_path / "out"), "--links", str(links)]) == 0
    gvl = (tmp_path / "out" / "TtbBeltControl" / "GVLs" / "GVL_IO.TcGVL").read_text(encoding="utf-8-sig")
    assert "{attribute 'TcLinkTo' := 'TIID^Term 2 (EL5001)^Channel 1^Value'}" in gvl
    links.write_text('[links]\nNoSuchSignal = "TIID^x"\n', encoding="utf-8")
    with pytest.raises(ExportError, match="links name signals that io.toml does not define: NoSuchSignal"):
        _run(["export", "twincat", str(tmp_path / "out"), "--links", str(links)])


def test_the_export_uses_nothing_posix_only():
    """It runs on Windows, where TwinCAT lives: no POSIX-only modules, no shell."""
    for path in sorted(TWINCAT_PACKAGE.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        imported = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
                    for alias in node.names}
        imported |= {node.module.split(".")[0] for node in ast.walk(tree)
                     if isinstance(node, ast.ImportFrom) and node.module}
        assert not imported & POSIX_ONLY_MODULES, f"{path.name} imports {imported & POSIX_ONLY_MODULES}"
        calls = [node for node in ast.walk(tree) if isinstance(node, ast.keyword) and node.arg == "shell"]
        assert not calls, f"{path.name} runs a shell"


def test_force_replaces_a_file_changed_since_the_last_export(tmp_path, capsys):
    assert _run(["export", "twincat", str(tmp_path)]) == 0
    gvl = tmp_path / "TtbBeltControl" / "GVLs" / "GVL_IO.TcGVL"
    gvl.write_bytes(gvl.read_bytes() + b"\r\n")
    with pytest.raises(ExportError, match="export with --force"):
        _run(["export", "twincat", str(tmp_path)])
    capsys.readouterr()
    assert _run(["export", "twincat", str(tmp_path), "--force"]) == 0
    assert f"replaced (--force), it was not as the last export left it: {gvl}" in capsys.readouterr().out
    assert not gvl.read_bytes().endswith(b"\r\n")
