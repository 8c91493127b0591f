"""The commands the README and the reference pages name exist, with every option they name: each command line
of their code blocks and code spans is checked against the command's own --help (a node's -p names against
its parameter list), each make target against the Makefile."""

from __future__ import annotations

import contextlib
import functools
import importlib
import io
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = ["README.md", "SECURITY.md", *sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))]
MODULES = {"drs_bag": "drs_ros.cli.bag", "drs_assess": "drs_ros.cli.assess", "drs_simulate": "drs_ros.cli.simulate",
           "drs_pairs": "drs_ros.cli.pairs", "drs_calibrate": "drs_ros.cli.calibrate", "drs_demo": "drs_ros.cli.demo",
           "risk_node": "drs_ros.ros.node", "risk_lifecycle_node": "drs_ros.ros.node",
           "v2x_bridge": "drs_ros.ros.v2x_bridge"}
NODES = ("risk_node", "risk_lifecycle_node", "v2x_bridge")


def command_lines(text: str) -> list[str]:
    """The lines of code blocks (continuations joined) and the code spans that start with one of our commands."""
    lines = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S):
        lines += block.replace("\\\n", " ").splitlines()
    lines += re.findall(r"`([^`\n]+)`", re.sub(r"```.*?```", "", text, flags=re.S))
    out = []
    for line in lines:
        line = re.sub(r"^\s*(\$ )?(ros2 run drs_ros |\.venv/bin/)?", "", line.split("#")[0]).strip()
        if line.split(" ")[0] in MODULES or line.startswith("make "):
            out.append(line)
    return out


@functools.cache
def help_text(script: str, sub: str | None) -> str:
    """The command's --help, from its own ``main`` in this process (the same argparse text as a real run, which
    test_packaging's installed-wheel test makes for every script, for a fraction of a process start each)."""
    module = importlib.import_module(MODULES[script])
    argv = [*([sub] if sub else []), "--help"]
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        try:
            code = module.main([script, *argv] if script in NODES else argv)   # a node's argv has its name first
        except SystemExit as exc:
            code = exc.code
    return out.getvalue() if code in (0, None) else ""


def _checked(line: str) -> list[str]:
    """What of one command line is not in its command's help (empty: all there)."""
    words = line.replace("[", " ").replace("]", " ").replace("|", " ").replace("(", " ").replace(")", " ").split()
    script = words[0]
    if script == "make":
        targets = set(re.findall(r"^([a-z][a-z-]*):", (ROOT / "Makefile").read_text(), flags=re.M))
        return [] if words[1] in targets else [f"make target {words[1]}"]
    ros = words.index("--ros-args") if "--ros-args" in words else len(words)
    sub = next((w for w in words[1:ros] if not w.startswith("-")), None)
    text = help_text(script, sub) if sub and help_text(script, sub) else help_text(script, None)
    if not text:
        return [f"{script} --help failed"]
    missing = [flag for flag in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", " ".join(words[1:ros]))
               if flag != "--help"
               if flag != "--help" and not re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", text)]
    if script in NODES:
        for name in re.findall(r"-p\s+([A-Za-z_][A-Za-z0-9_]*):=", " ".join(words[ros:])):
            if not re.search(rf"^\s+{name}\s", text, flags=re.M):
                missing.append(f"parameter {name}")
    return missing


@pytest.mark.parametrize("page", PAGES)
def test_every_command_a_page_names_exists_with_its_options(page):
    lines = command_lines((ROOT / page).read_text())
    if page == "README.md":
        assert len(lines) >= 10, lines          # the README's commands were found
    wrong = {line: missing for line in lines if (missing := _checked(line))}
    assert not wrong, wrong


def test_the_checker_finds_what_does_not_exist():
    assert _checked("drs_calibrate levels --pairs P --params D.yaml --out N.yaml --budgett 12") == ["--budgett"]
    assert _checked("risk_node --ros-args -p rate_Hz:=1.0") == ["parameter rate_Hz"]
    assert _checked("make nothing-here") == ["make target nothing-here"]
    assert _checked("drs_bag play BAG --wait-for-topics /drs/risk") == []
