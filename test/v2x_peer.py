"""Test helper process: the V2X side of a roadside unit's radio, over UDP on loopback.

    python -m test.v2x_peer send --port P [--seconds S]    CAMs of a closing pair (:func:`closing_pair`) at 10 Hz,
                                                            generated now
    python -m test.v2x_peer listen --port P --out FILE     writes each datagram received as a hex line; touches
                                                            FILE.ready once bound; ends once --sent FILE exists
                                                            and every event of its DENMs was cancelled, or after
                                                            --timeout seconds
    python -m test.v2x_peer listen-cpm --port P --out FILE  the same for CPMs; ends once the CPM of reference time
        --until ITS_MS                                       --until has come (the last one expected)
"""

from __future__ import annotations

import argparse
import socket
import time
from collections.abc import Iterator
from pathlib import Path

from drs_ros.v2x import SiteFrame, VehicleState, codec, encode_cam, units

SITE = SiteFrame(48.1374, 11.5755)
FOLLOWER, LEADER = 101, 102


def closing_pair(t: float, its_ms: int) -> list[VehicleState]:
    """A follower at 25 m/s closing on a car standing 70 m ahead, braking at 8 m/s^2 from t = 1 s to a stop
    1.5 m behind it (centroids, site frame)."""
    tb = min(max(t - 1.0, 0.0), 25.0 / 8.0)
    x = 30.0 + 25.0 * min(t, 1.0) + 25.0 * tb - 4.0 * tb * tb
    v = 25.0 - 8.0 * tb
    a = -8.0 if 0 < tb < 25.0 / 8.0 else 0.0
    return [VehicleState(FOLLOWER, its_ms, x, 0.0, 0.0, v, a), VehicleState(LEADER, its_ms, 100.0, 0.0, 0.0, 0.0, 0.0)]


def send(port: int, seconds: float) -> None:
    out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    start = time.monotonic()
    for k in range(round(seconds * 10)):
        while time.monotonic() < start + 0.1 * k:       # the CAM rate, against the clock (not a settle sleep)
            time.sleep(0.002)
        its = units.timestamp_its(time.time())
        for state in closing_pair(0.1 * k, its):
            out.sendto(encode_cam(state, SITE), ("127.0.0.1", port))


def _heard(port: int, out: Path, timeout: float) -> Iterator[bytes]:
    """Each datagram arriving on ``port`` (written to ``out`` as a hex line first), for ``timeout`` s at most;
    ``out``.ready is touched once the socket is bound."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", port))
    sock.settimeout(0.2)
    Path(f"{out}.ready").touch()
    deadline = time.monotonic() + timeout
    with open(out, "w") as f:
        while time.monotonic() < deadline:
            try:
                data = sock.recv(65535)
            except TimeoutError:
                yield b""
                continue
            f.write(data.hex() + "\n")
            f.flush()
            yield data


def listen(port: int, out: Path, timeout: float, sent: Path) -> None:
    """Until the sender is done (``sent`` exists) and every event it heard of is cancelled: under load an event
    may end (a CAM refused as stale leaves a frame without its vehicle) and a second begin, so the first
    cancellation is not the end."""
    heard, open_ = False, set()
    for data in _heard(port, out, timeout):
        if data:
            management = codec.decode("DENM", data)["denm"]["management"]
            action = (management["actionID"]["originatingStationID"], management["actionID"]["sequenceNumber"])
            heard = True
            (open_.discard if "termination" in management else open_.add)(action)
        if heard and not open_ and sent.exists():
            return


def listen_cpm(port: int, out: Path, timeout: float, until_its: int) -> None:
    """Until the CPM (each segment) of reference time ``until_its`` has come, or ``timeout`` s."""
    from drs_ros.v2x.cpm import PDU

    for data in _heard(port, out, timeout):
        if not data:
            continue
        management = codec.decode(PDU, data, codec.CPM_TYPES_DIR)["payload"]["managementContainer"]
        info = management.get("segmentationInfo", {"totalMsgNo": 1, "thisMsgNo": 1})
        if management["referenceTime"] == until_its and info["thisMsgNo"] == info["totalMsgNo"]:
            return


def main() -> None:
    ap = argparse.ArgumentParser(prog="v2x_peer")
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("send")
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--seconds", type=float, default=9.0)
    p = sub.add_parser("listen")
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--timeout", type=float, default=60.0)
    p.add_argument("--sent", type=Path, required=True, help="a file the test touches once the CAMs are sent")
    p = sub.add_parser("listen-cpm")
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--timeout", type=float, default=60.0)
    p.add_argument("--until", type=int, required=True, help="the reference time (TimestampIts) of the last CPM")
    args = ap.parse_args()
    if args.command == "send":
        send(args.port, args.seconds)
    elif args.command == "listen-cpm":
        listen_cpm(args.port, args.out, args.timeout, args.until)
    else:
        listen(args.port, args.out, args.timeout, args.sent)


if __name__ == "__main__":
    main()
