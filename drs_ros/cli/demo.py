"""drs_demo: the whole live chain on a shipped bag, over loopback only.

Starts risk_node with config/risk_node.yaml and sim time, records /drs/risk
and /drs/conflicts with drs_bag record, plays the bag (with its /clock) into
the node with drs_bag play once the graph is matched end to end (the node has
matched the player's topics, by its own /diagnostics, and the recorder the
node's), then prints a per-level summary, the conflicts and
the output bag's path.

DDS stays on this host: every process gets the Fast DDS loopback profile
(config/fastdds_loopback.xml: shared memory + UDPv4 on 127.0.0.1 only) and
ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT; where a private network
namespace can be made (unshare -n, as root), the chain runs inside one too.
"""

from __future__ import annotations

import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drs_ros.cli.common import add_force, parser, refuse_existing, run
from drs_ros.paths import shipped

PROG = "drs_demo"


def loopback_env(domain_id: int | None = None, log_dir: str | None = None) -> dict[str, str]:
    """Environment that keeps DDS on loopback (docs/design.md, Environment)."""
    env = dict(os.environ)
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(shipped("config/fastdds_loopback.xml"))
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SYSTEM_DEFAULT"
    env["RMW_IMPLEMENTATION"] = "rmw_fastrtps_cpp"
    env["ROS_DOMAIN_ID"] = str(domain_id if domain_id is not None else random.randint(100, 200))
    env["ROS_LOG_DIR"] = log_dir or tempfile.mkdtemp(prefix="drs_ros_log_")
    env["PYTHONUNBUFFERED"] = "1"
    return env


def can_unshare() -> bool:
    """Whether a private network namespace can be made here."""
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        return False
    try:
        return subprocess.run(["unshare", "-n", "true"], capture_output=True, timeout=10).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def chain_script(bag: Path, out: Path, rate: float, params_file: Path, road: Path | None,
                 extra_node_args: Sequence[str] = ()) -> str:
    """The bash script of the chain (node, recorder, player); exits with the first failure."""
    py = shlex.quote(sys.executable)
    ready = out.with_name(f".{out.name}.ready")       # the recorder has matched the node's outputs
    node_args = ["--ros-args", "--params-file", str(params_file), "-p", "use_sim_time:=true"]
    if road is not None:
        node_args += ["-p", f"road_file:={road}"]
    node_args += list(extra_node_args)
    return f"""
set -u
rm -f {shlex.quote(str(ready))}
{py} -m drs_ros.ros.node {" ".join(shlex.quote(a) for a in node_args)} &
NODE=$!
{py} -m drs_ros.cli.bag record --topics /drs/risk /drs/conflicts --out {shlex.quote(str(out))} --idle-timeout 3 \
    --type /drs/conflicts=drs_msgs/msg/ConflictArray --ready-file {shlex.quote(str(ready))} &
REC=$!
while [ ! -f {shlex.quote(str(ready))} ]; do kill -0 $REC 2>/dev/null || exit 1; sleep 0.05; done
rm -f {shlex.quote(str(ready))}
{py} -m drs_ros.cli.bag play {shlex.quote(str(bag))} --rate {rate} --wait-for-subscribers 30 \
    --wait-for-topics /drs/risk /drs/conflicts --wait-for-input-of risk_node
PLAY=$?
wait $REC
REC_RC=$?
kill -INT $NODE
wait $NODE
NODE_RC=$?
[ $PLAY -eq 0 ] && [ $REC_RC -eq 0 ] && [ $NODE_RC -eq 0 ]
"""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    ap = parser(PROG, __doc__)
    ap.add_argument("--bag", type=Path, default=None, help="input bag (default: bags/sumo_highway)")
    ap.add_argument("--out", type=Path, default=Path("out/risk_live"), help="output bag (default out/risk_live)")
    ap.add_argument("--rate", type=float, default=5.0, help="playback speed factor (default 5)")
    ap.add_argument("--params-file", type=Path, default=None,
                    help="risk_node parameters (default config/risk_node.yaml)")
    add_force(ap)
    args = ap.parse_args(argv)
    bag = args.bag or shipped("bags/sumo_highway")
    params_file = args.params_file or shipped("config/risk_node.yaml")
    road = bag / "road.yaml"
    refuse_existing(args.out, args.force)
    if args.out.exists():           # the recorder writes under the final name: the old bag goes first
        shutil.rmtree(args.out)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    env = loopback_env(log_dir=str(args.out.parent / "ros_log"))
    script = chain_script(bag, args.out.resolve(), args.rate, params_file, road if road.is_file() else None)
    isolated = can_unshare()
    cmd = ["unshare", "-n", "bash", "-c", "ip link set lo up\n" + script] if isolated else ["bash", "-c", script]
    print(f"{PROG}: playing {bag} at {args.rate:g}x into risk_node "
          f"({'private network namespace, ' if isolated else ''}DDS on loopback only)", flush=True)
    res = subprocess.run(cmd, env=env, timeout=1800)
    if res.returncode != 0 or not args.out.exists():
        print(f"{PROG}: error: the chain failed (exit {res.returncode}); ROS logs in {env['ROS_LOG_DIR']}",
              file=sys.stderr)
        return 1
    print(summarize(args.out))
    print(drivers_comparison(bag, node_thresholds(params_file)))
    return 0


def node_thresholds(params_file: Path) -> tuple[float, float, float]:
    """The level thresholds risk_node uses with a --params-file: its level_* parameters where set, else
    those of its DRS parameter file (the project's default when params_file is empty)."""
    from drs_ros.assessment import LEVEL_PARAMETERS
    from drs_ros.model import ParameterError, load_parameters
    from drs_ros.model.yamlio import load_yaml
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    data = load_yaml(params_file, ParameterError, "risk_node parameter file")
    node: dict = {}
    if isinstance(data, dict) and data:
        node = dict(next(iter(data.values())) or {}).get("ros__parameters") or {}
    pfile = load_parameters(node.get("params_file") or shipped(DEFAULT_DRS_PARAMETERS))
    return pfile.guards.with_overrides(level_thresholds=[node.get(name) for name in LEVEL_PARAMETERS]).level_thresholds


def drivers_comparison(bag: Path, thresholds: tuple[float, float, float]) -> str:
    """What the drivers of the played bag did: the share of vehicle-frames whose recorded acceleration is at
    or below each level threshold (levels that track danger should be of that order)."""
    from drs_ros.bag import read_bag_recording
    from drs_ros.model.risk import LEVEL_NAMES

    accel = np.concatenate([f.a for f in read_bag_recording(bag).frames])
    shares = ", ".join(f"<= {t:g} m/s^2 (level {name} or above): {np.mean(accel <= t):.1%}"
                       for name, t in zip(LEVEL_NAMES[1:], thresholds))
    return f"drivers in the played bag braked at {shares}"


def summarize(out: Path) -> str:
    """Per-level counts of a recorded /drs/risk bag."""
    from drs_ros.bag import read_bag
    from drs_ros.bag.layout import RISK_TOPIC
    from drs_ros.model.risk import LEVEL_NAMES
    from msg_adapters import cloud_to_array

    levels = np.zeros(4, dtype=np.int64)
    frames = rows = 0
    with read_bag(out) as bag:
        for _, _, msg in bag.messages([RISK_TOPIC]):
            pts = cloud_to_array(msg)
            levels += np.bincount(pts["level"].astype(np.int64), minlength=4)[:4]
            frames += 1
            rows += pts.shape[0]
    above = np.cumsum(levels[::-1])[::-1]      # this level or a higher one
    table = "\n".join(f"  {n:<9} {c:>7}  ({c / max(rows, 1):6.1%}; this level or above {a / max(rows, 1):6.1%})"
                      for n, c, a in zip(LEVEL_NAMES, levels, above))
    return (f"{PROG}: {frames} risk frames, {rows} vehicle rows\nlevels:\n{table}\n{conflict_summary(out)}\n"
            f"output bag: {out.resolve()}")


def conflict_summary(out: Path) -> str:
    """The conflict events of a recorded /drs/conflicts (those closed, and those open after the last frame)."""
    from collections import Counter

    from drs_ros.bag import read_bag
    from msg_adapters.conflicts import message_to_conflict

    events: list = []
    last = None
    with read_bag(out) as bag:
        if "/drs/conflicts" not in bag.topics:
            return "conflicts: none recorded"
        for _, _, msg in bag.messages(["/drs/conflicts"]):
            events.extend(message_to_conflict(c) for c in msg.closed)
            last = msg
    events.extend(message_to_conflict(c) for c in (last.open if last is not None else []))
    kinds = Counter(ev.type for ev in events)
    worst = min((ev.min_ttc for ev in events), default=float("inf"))
    return (f"conflicts (SSAM / SUMO SSM style, docs/conflicts.md): {len(events)} "
            f"({', '.join(f'{k} {n}' for k, n in sorted(kinds.items())) or 'none'}), least TTC {worst:.2f} s")


def cli() -> None:
    """Console-script wrapper."""
    sys.exit(run(PROG, main))


if __name__ == "__main__":
    cli()
