"""Packaging the ROS way: colcon build, ament index resolution as `ros2 run` does it, --params-file
with a /** key; and pip's wheel with the same data files."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from msg_adapters.interfaces import PACKAGES
from test.helpers import ROOT
from test.netns import requires_netns, ros_env, run_in_netns

SOURCES = ("package.xml", "setup.py", "setup.cfg", "resource", "drs_ros", "msg_adapters", "config", "bags")
BIN = Path(sys.executable).parent


@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory):
    ws = tmp_path_factory.mktemp("ws")
    src = ws / "src" / "drs_ros"
    src.mkdir(parents=True)
    for name in SOURCES:
        (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(ROOT / name, src / name)
    env = dict(os.environ, PATH=f"{BIN}:{os.environ['PATH']}")
    res = subprocess.run([str(BIN / "colcon"), "build", "--base-paths", "src"], cwd=ws, env=env,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    return ws / "install"


def test_colcon_install_layout(colcon_install):
    prefix = colcon_install / "drs_ros"
    assert os.access(prefix / "lib" / "drs_ros" / "risk_node", os.X_OK)
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages" / "drs_ros").is_file()
    assert (prefix / "share" / "drs_ros" / "package.xml").is_file()
    for name in ("drs_paper.yaml", "idm_paper.yaml", "drpfm_paper.yaml", "risk_node.yaml", "fastdds_loopback.xml"):
        assert (prefix / "share" / "drs_ros" / "config" / name).is_file(), name
    assert (prefix / "share" / "drs_ros" / "bags" / "sumo_highway" / "metadata.yaml").is_file()


def _ros2_run_path(install: Path) -> str:
    """What `ros2 run drs_ros risk_node` executes: <get_package_prefix>/lib/drs_ros/risk_node."""
    res = subprocess.run(["bash", "-c", f"source {install}/setup.bash && {sys.executable} -c "
                          "'from ament_index_python.packages import get_package_prefix; "
                          "print(get_package_prefix(\"drs_ros\"))'"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    return str(Path(res.stdout.strip()) / "lib" / "drs_ros" / "risk_node")


def test_ament_index_resolves_risk_node(colcon_install):
    path = _ros2_run_path(colcon_install)
    assert path == str(colcon_install / "drs_ros" / "lib" / "drs_ros" / "risk_node")
    assert os.access(path, os.X_OK)


@requires_netns
def test_ros2_run_with_params_file_wildcard_key(colcon_install, tmp_path):
    params = tmp_path / "params.yaml"
    params.write_text("/**:\n  ros__parameters:\n    rate_hz: 20.0\n    publish_markers: true\n")
    exe = _ros2_run_path(colcon_install)
    res = run_in_netns(f"""
set +eu   # colcon's setup.bash reads unset variables
source {colcon_install}/setup.bash
{exe} --ros-args --params-file {params} -r objects:=/tracker/objects > {tmp_path}/node.log 2>&1 &
NODE=$!
# Its start-up line is logged once it has subscribed (60 s: a loaded CI machine took over 10 s to get there).
for i in $(seq 600); do grep -q "risk_node:" {tmp_path}/node.log && break; sleep 0.1; done
kill -TERM $NODE
# It stops on SIGTERM by itself (a node that ignored it would still run after 20 s, a hang, not slowness).
for i in $(seq 400); do kill -0 $NODE 2>/dev/null || break; sleep 0.05; done
kill -0 $NODE 2>/dev/null && {{ echo "still running after SIGTERM"; kill -KILL $NODE; }}
wait $NODE
echo "rc=$?"
cat {tmp_path}/node.log
""", timeout=120, env=ros_env(), logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "/tracker/objects" in res.stdout and "20 Hz" in res.stdout, res.stdout
    assert "rc=0" in res.stdout and "still running" not in res.stdout, res.stdout


@requires_netns
def test_bad_node_parameter_is_one_clear_line(tmp_path):
    res = run_in_netns(f"set +e; $PY -m drs_ros.ros.node --ros-args -p input_format:=lidar 2> {tmp_path}/err.log; "
                       f"echo rc=$?; cat {tmp_path}/err.log", timeout=60)
    assert "rc=1" in res.stdout and "input_format must be one of cloud | markers | autoware_tracked" in res.stdout
    assert "Traceback" not in res.stdout


def test_pip_wheel_carries_data_files_and_scripts(tmp_path):
    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-w",
                          str(tmp_path), str(ROOT)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    wheel = next(tmp_path.glob("drs_ros-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    data = [n for n in names if ".data/data/" in n]
    assert any(n.endswith("share/ament_index/resource_index/packages/drs_ros") for n in data)
    assert any(n.endswith("share/drs_ros/config/risk_node.yaml") for n in data)
    assert any(n.endswith("share/drs_ros/launch/risk_node.launch.xml") for n in data)
    # The interface definitions travel as package data: rosbags reads them in an installed package.
    assert "msg_adapters/interfaces/autoware_perception_msgs/msg/TrackedObjects.msg" in names
    assert "msg_adapters/interfaces/derived_object_msgs/CMakeLists.txt" in names
    assert any(n.endswith("share/drs_ros/package.xml") for n in data)
    entry_points = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("entry_points.txt"))).decode()
    for script in ("risk_node", "drs_bag", "drs_assess", "drs_simulate", "drs_pairs", "drs_demo"):
        assert f"{script} = " in entry_points


def test_declared_dependencies_agree_with_the_pins():
    # One meaning, one place: setup.py declares ranges, requirements.txt pins a version inside each.
    from packaging.requirements import Requirement

    pins = {}
    for line in (ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            pinned = Requirement(line)
            pins[pinned.name.lower()] = str(pinned.specifier).removeprefix("==")
    namespace: dict = {}
    source = (ROOT / "setup.py").read_text()
    exec(source[:source.index("setup(")].replace("from setuptools import find_packages, setup", ""), namespace)
    for spec in (namespace["RUNTIME"] + namespace["ROS"] + namespace["TEST"] + namespace["SUMO"] + namespace["V2X"]
                 + namespace["SCIENCE"] + namespace["BATCH"] + namespace["MAPS"] + namespace["FAST"]):
        req = Requirement(spec)
        assert req.name.lower() in pins, f"{req.name} is declared in setup.py but not pinned in requirements.txt"
        assert req.specifier.contains(pins[req.name.lower()]), (spec, pins[req.name.lower()])
    # Every module the runtime imports from PyPI is declared.
    declared = {Requirement(s).name.lower() for s in namespace["RUNTIME"]}
    assert {"numpy", "pyyaml", "pandas", "pyarrow", "tqdm", "rosbags", "mcap", "mcap-ros2-support",
            "scipy"} <= declared
    # ... and no more: figures, Dask and V2X are extras, not the node's.
    assert not declared & {"matplotlib", "dask", "distributed", "asn1tools", "pymap3d", "lanelet2", "sumolib",
                           "numba"}


SCRIPTS = ("risk_node", "risk_lifecycle_node", "v2x_bridge", "drs_bag", "drs_assess", "drs_simulate", "drs_pairs",
           "drs_demo", "drs_calibrate")


@requires_netns
def test_the_wheel_installs_into_a_fresh_venv_and_every_command_runs(tmp_path):
    # pip install of the wheel (with the ros extra) into an empty venv: every declared dependency comes with
    # it (the pins as constraints, so the registry's cache serves them); every console script answers --help;
    # real commands run: an assessment, a conversion and its info, and risk_node's start-up checks.
    wheels = tmp_path / "wheels"
    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w",
                          str(wheels), str(ROOT)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    wheel = next(wheels.glob("drs_ros-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    # --no-compile: the venv's modules are compiled as they are imported, not all of them (half of pip's time).
    res = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q", "--no-compile", "-c",
                          str(ROOT / "requirements.txt"), f"{wheel}[ros]"], capture_output=True, text=True,
                         timeout=900)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    bin_ = venv / "bin"
    elsewhere = tmp_path / "elsewhere"          # not the source tree: the installed package must do
    elsewhere.mkdir()
    # Every script at once (each start-up is mostly imports).
    helps = {script: subprocess.Popen([str(bin_ / script), "--help"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True, cwd=elsewhere) for script in SCRIPTS}
    for script, proc in helps.items():
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0 and "usage:" in out, (script, out[-500:], err[-2000:])
    res = subprocess.run([str(bin_ / "drs_assess"), str(ROOT / "test" / "fixtures" / "scene_small.csv")],
                         capture_output=True, text=True, timeout=120, cwd=elsewhere)
    assert res.returncode == 0 and res.stdout.startswith("t,t_source,id,"), res.stderr
    bag = tmp_path / "bag"
    res = subprocess.run([str(bin_ / "drs_bag"), "convert", "--format", "scene",
                          str(ROOT / "test" / "fixtures" / "scene_sumo_highway.csv"), "--out", str(bag)],
                         capture_output=True, text=True, timeout=300, cwd=elsewhere)
    assert res.returncode == 0, res.stderr
    res = subprocess.run([str(bin_ / "drs_bag"), "info", str(bag)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "101 msgs" in res.stdout, res.stdout + res.stderr
    # An Autoware bag, converted and replayed from the installed package's definitions (nothing built here).
    aw = tmp_path / "aw"
    res = subprocess.run([str(bin_ / "drs_bag"), "convert", "--format", "scene", "--objects-type", "autoware_tracked",
                          str(ROOT / "test" / "fixtures" / "scene_sumo_highway.csv"), "--out", str(aw)],
                         capture_output=True, text=True, timeout=300, cwd=elsewhere)
    assert res.returncode == 0, res.stderr
    res = subprocess.run([str(bin_ / "drs_bag"), "replay", str(aw), "--out", str(tmp_path / "aw_out")],
                         capture_output=True, text=True, timeout=300, cwd=elsewhere)
    assert res.returncode == 0 and "101 frames (0 skipped)" in res.stdout, res.stdout + res.stderr
    res = run_in_netns(f"cd {elsewhere}\n{bin_ / 'risk_node'} --ros-args -p rate_Hz:=1.0 2> err.log || "
                       f"echo rc=$?; cat err.log", timeout=120)
    assert "rc=1" in res.stdout and "unknown parameter(s) rate_Hz" in res.stdout, res.stdout + res.stderr
    # No interface package is built in this venv: risk_node starts all the same, says once that it publishes no
    # conflicts (drs_msgs missing) and how to build it, and stops cleanly.
    res = run_in_netns(f"""cd {elsewhere}
{bin_ / 'risk_node'} > node.log 2>&1 &
NODE=$!
for i in $(seq 300); do grep -q "cloud input on /drs/objects" node.log && break; sleep 0.1; done
kill -INT $NODE; wait $NODE; echo rc=$?; cat node.log""", timeout=120, logs=tmp_path)
    assert "rc=0" in res.stdout, res.stdout + res.stderr
    assert "conflicts not published: message type drs_msgs/msg/ConflictArray is not available" in res.stdout
    assert "msg_adapters.interfaces.build" in res.stdout and "cloud input on /drs/objects" in res.stdout
    _bare_then_extras(bin_, tmp_path, elsewhere, wheel, aw)


def _bare_then_extras(bin_: Path, tmp_path: Path, elsewhere: Path, wheel: Path, bag: Path) -> None:
    """The bare install has no figures, Dask or V2X, and says so in one line where they are asked for; the
    extras, installed on top, bring them: a per-pair fit on Dask and a replay's conflict figure run."""
    def run(*cmd: object) -> subprocess.CompletedProcess:
        return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=900, cwd=elsewhere)

    for module in ("matplotlib", "dask", "distributed", "asn1tools", "pymap3d"):
        assert run(bin_ / "python", "-c", f"import {module}").returncode != 0, f"{module} came with the bare install"
    pairs = ROOT / "test" / "fixtures" / "pairs"
    fit = (bin_ / "drs_calibrate", "fit", "--per-pair", "--model", "idm", "--pairs", pairs, "--particles", "8",
           "--iterations", "12", "--refine-iterations", "0", "--drop-invalid", "--workers", "1")
    wants = {"batch": run(*fit, "--out", tmp_path / "fit_bare"),
             "science": run(bin_ / "drs_bag", "replay", bag, "--out", tmp_path / "fig_bare", "--figures"),
             "v2x": run(bin_ / "drs_bag", "replay", bag, "--out", tmp_path / "denm_bare", "--v2x-origin", "48,11")}
    for extra, res in wants.items():
        assert res.returncode == 1 and f"pip install 'drs_ros[{extra}]'" in res.stderr, (extra, res.stderr[-2000:])
        assert "Traceback" not in res.stderr
    res = run(bin_ / "python", "-m", "pip", "install", "-q", "--no-compile", "-c", ROOT / "requirements.txt",
              f"{wheel}[ros,science,batch,v2x]")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    res = run(*fit, "--out", tmp_path / "fit")
    assert res.returncode == 0 and "1 Dask workers" in res.stdout, res.stdout[-2000:] + res.stderr[-3000:]
    res = run(bin_ / "drs_bag", "replay", bag, "--out", tmp_path / "fig", "--figures", "--v2x-origin", "48,11")
    assert res.returncode == 0 and (tmp_path / "fig" / "conflicts.png").is_file(), res.stderr[-3000:]
    assert (tmp_path / "fig" / "denm.jsonl").is_file()


def test_package_xml_declares_every_ros_package_the_code_imports():
    import xml.etree.ElementTree as ET

    declared = {e.text for e in ET.parse(ROOT / "package.xml").getroot() if e.tag.endswith("depend")}
    ros_packages = set()
    for path in [*ROOT.glob("drs_ros/**/*.py"), *ROOT.glob("msg_adapters/**/*.py")]:
        text = path.read_text()
        ros_packages |= set(re.findall(r"^\s*(?:from|import) ([a-z_]+(?:_msgs|_interfaces)|rclpy|ament_index_python)\b",
                                       text, flags=re.M))
        ros_packages |= set(re.findall(r'"([a-z_]+_msgs|builtin_interfaces)/msg/', text))
    assert ros_packages and ros_packages <= declared, sorted(ros_packages - declared)


def test_colcon_skips_interface_packages_an_underlay_already_has(tmp_path):
    # The venv (make built the packages into it) stands for a sourced ROS installation: colcon, asked to build
    # the interface packages, finds them there and installs nothing of its own.
    env = dict(os.environ, PATH=f"{BIN}:{os.environ['PATH']}", AMENT_PREFIX_PATH=sys.prefix)
    res = subprocess.run([str(BIN / "colcon"), "build", "--base-paths", str(ROOT / "msg_adapters" / "interfaces"),
                          "--cmake-args", "-DBUILD_TESTING=OFF"], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    for package in PACKAGES:
        log = (tmp_path / "log" / "latest_build" / package / "stdout.log").read_text()
        assert f"{package} is already installed in {Path(sys.prefix).resolve()}: not building it again" in log
        assert not list((tmp_path / "install" / package).glob("lib/*.so"))


LAUNCH_NODES = {"risk_node": "drs_ros.ros.node", "v2x_bridge": "drs_ros.ros.v2x_bridge"}


@pytest.mark.parametrize("launch", sorted((ROOT / "launch").glob("*.launch.xml")), ids=lambda p: p.name)
def test_launch_files_start_real_executables_with_their_real_parameters(launch):
    # ros2 launch is not among the wheels: the file is checked against what it names. Every node is one of the
    # package's console scripts under its own name; every parameter (inline, or a key of the parameter file it
    # loads) is one the node declares; every remap is one of the node's topics; every $(var) is an <arg>.
    import importlib
    import xml.etree.ElementTree as ET

    import yaml

    root = ET.parse(launch).getroot()
    args = {a.get("name") for a in root.iter("arg")}
    entry_points = (ROOT / "setup.py").read_text()
    nodes = list(root.iter("node"))
    assert nodes
    for node in nodes:
        exe = node.get("exec")
        assert node.get("pkg") == "drs_ros" and f'"{exe} = ' in entry_points, exe
        module = importlib.import_module(LAUNCH_NODES[exe])
        assert node.get("name") == module.NODE_NAME and node.get("namespace") in ("/drs", "$(var namespace)")
        names = set(module.PARAMETERS)
        for param in node.iter("param"):
            if param.get("from"):
                path = Path(param.get("from").replace("$(var params_file)", "$(find-pkg-share drs_ros)/config/"
                                                      "risk_node.yaml").replace("$(find-pkg-share drs_ros)", str(ROOT)))
                doc = yaml.safe_load(path.read_text())
                keys = set(next(iter(doc.values()))["ros__parameters"])
                assert keys <= names, sorted(keys - names)
            else:
                assert param.get("name") in names, param.get("name")
        topics = {v for k, v in vars(module).items() if k.endswith("_TOPIC")}
        for remap in node.iter("remap"):
            assert remap.get("from") in topics, remap.get("from")
    for used in re.findall(r"\$\(var (\w+)\)", launch.read_text()):
        assert used in args, used
    default = next(a for a in root.iter("arg") if a.get("name") == "params_file").get("default")
    assert default == "$(find-pkg-share drs_ros)/config/risk_node.yaml"


def test_every_data_file_of_the_packages_is_package_data():
    """A file the code reads at run time (the ASN.1 modules, the interface definitions) is in the wheel only where
    setup.py's package_data names it: every tracked file of the packages that is not Python must match."""
    import ast
    from pathlib import PurePosixPath

    call = next(node for node in ast.walk(ast.parse((ROOT / "setup.py").read_text()))
                if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "setup")
    package_data = ast.literal_eval(next(k.value for k in call.keywords if k.arg == "package_data"))
    patterns = [f"{package.replace('.', '/')}/{pattern}" for package, globs in package_data.items()
                for pattern in globs]
    tracked = subprocess.run(["git", "ls-files", "drs_ros", "msg_adapters"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    data = [PurePosixPath(f) for f in tracked if not f.endswith(".py")]

    def named(path: PurePosixPath, pattern: str) -> bool:     # a glob of setuptools: "*" stays within a folder
        return len(path.parts) == len(PurePosixPath(pattern).parts) and path.match(pattern)

    assert data and [str(f) for f in data if not any(named(f, p) for p in patterns)] == []
