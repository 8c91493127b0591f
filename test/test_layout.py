"""The layout's rules, read from the code: rclpy only in drs_ros.ros; every import runs down the declared order of
layers (drs_ros.LAYERS), including imports inside functions and for types; every error derives from
DrsRosError."""

from __future__ import annotations

import ast
import importlib
import inspect
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import drs_ros
from drs_ros.errors import DrsRosError
from test.helpers import ROOT

PACKAGES = (ROOT / "drs_ros", ROOT / "msg_adapters")


def _modules() -> list[Path]:
    return sorted(p for root in PACKAGES for p in root.rglob("*.py") if "interfaces" not in p.parts[-2:])


def _unit(path: Path) -> str:
    """The layer unit of a file: msg_adapters, or the drs_ros subpackage or top-level module it belongs to."""
    rel = path.relative_to(ROOT).parts
    if rel[0] == "msg_adapters":
        return "msg_adapters"
    return rel[1].removesuffix(".py")


def _imported(path: Path) -> Iterator[tuple[int, str]]:
    """(line, absolute module name) of every import in the file."""
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            yield from ((node.lineno, a.name) for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                yield node.lineno, ".".join([*base, node.module] if node.module else base)
            else:
                yield node.lineno, node.module or ""


def _layer_of() -> dict[str, int]:
    return {unit: i for i, layer in enumerate(drs_ros.LAYERS) for unit in layer}


def test_every_module_is_in_a_declared_layer():
    layer = _layer_of()
    units = {_unit(p) for p in _modules()} - {"__init__"}
    assert units <= set(layer), sorted(units - set(layer))
    assert set(layer) <= units, sorted(set(layer) - units)      # no layer names a module that is gone


def test_imports_run_down_the_layers():
    layer = _layer_of()
    upward = []
    for path in _modules():
        source = _unit(path)
        if source == "__init__":
            continue
        for line, module in _imported(path):
            parts = module.split(".")
            target = ("msg_adapters" if parts[0] == "msg_adapters"
                      else parts[1] if parts[0] == "drs_ros" and len(parts) > 1 else None)
            if target is not None and target in layer and layer[target] > layer[source]:
                upward.append(f"{path.relative_to(ROOT)}:{line} ({source}) imports {module} ({target})")
    assert not upward, "\n".join(upward)


def test_only_the_ros_layer_imports_rclpy():
    outside = [f"{p.relative_to(ROOT)}:{line}" for p in _modules() if _unit(p) != "ros"
               for line, module in _imported(p) if module.split(".")[0] == "rclpy"]
    assert not outside, outside
    # The ROS layer itself imports rclpy only in its node modules: its package and its errors are free of it
    # (the commands import the errors).
    code = ("import sys, drs_ros.ros, drs_ros.ros.errors, drs_ros.cli.common, drs_ros.cli.bag; "
            "sys.exit(1 if any(m.split('.')[0] == 'rclpy' for m in sys.modules) else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert res.returncode == 0, res.stderr


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


# Exceptions that are signals, not errors: SIGTERM unwound as Ctrl-C is.
NOT_ERRORS = {"drs_ros.cli.common.Terminated"}


def test_every_error_derives_from_the_one_base():
    stray = []
    for path in _modules():
        module = importlib.import_module(_module_name(path))
        for _, obj in inspect.getmembers(module, inspect.isclass):
            name = f"{obj.__module__}.{obj.__qualname__}"
            if (issubclass(obj, BaseException) and obj.__module__ == module.__name__
                    and not issubclass(obj, DrsRosError) and name not in NOT_ERRORS):
                stray.append(name)
    assert not stray, stray
