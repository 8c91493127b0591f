"""Collective Perception Messages: the wire format against an encoding worked out by hand, the generation rules,
segmentation, every value within its type, reception and its refusals, and live == offline on loopback."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.model import VehicleFrame
from drs_ros.model.frame import CLASS_BICYCLE, CLASS_CAR, CLASS_PEDESTRIAN, CLASS_TRUCK, CLASS_UNKNOWN
from drs_ros.v2x import SiteFrame, V2XError, codec, units
from drs_ros.v2x.cpm import PDU, CpmReceiver, CpmService, CpmSettings, object_value
from test.netns import requires_netns, run_in_netns
from test.test_v2x import _bits, _free_udp_ports

SITE = SiteFrame(48.1374, 11.5755)
T = 1797600000.0                  # 2026-12-18
CPM_DIR = codec.CPM_TYPES_DIR


def _frame(rows: list[dict]) -> VehicleFrame:
    keys = ("id", "x", "y", "yaw", "v", "a", "length", "width")
    cols = {k: [r[k] for r in rows] for k in keys}
    return VehicleFrame.from_arrays(**cols, cls_=[r.get("cls", CLASS_CAR) for r in rows])


def _car(oid: int, x: float, y: float = 0.0, yaw: float = 0.0, v: float = 10.0, **kw) -> dict:
    return {"id": oid, "x": x, "y": y, "yaw": yaw, "v": v, "a": 0.0, "length": 4.5, "width": 1.8, **kw}


def _decoded(uper: bytes) -> tuple[dict, dict]:
    """The CPM and its containers decoded (id -> value)."""
    cpm = codec.decode(PDU, uper, CPM_DIR)
    names = {2: "OriginatingRsuContainer", 3: "SensorInformationContainer", 5: "PerceivedObjectContainer"}
    return cpm, {c["containerId"]: codec.decode(names[c["containerId"]], c["containerData"], CPM_DIR)
                 for c in cpm["payload"]["cpmContainers"]}


def _object_bits(oid: int, x_cm: int, y_cm: int, vx: int, vy: int, ax: int, ay: int, angle: int, length_dm: int,
                 width_dm: int, cls_bits: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """A PerceivedObject's fields (value, width), as drs_ros sends it, from the published constraints: (lo..hi)
    takes ceil(log2(hi - lo + 1)) bits, the value less lo."""
    return [
        (0, 1), (0b11110001110110, 14),           # extension bit; objectId, velocity, acceleration, angles,
        # dimensionY, dimensionX, age, sensorIdList and classification present (14 OPTIONALs)
        (oid, 16), (0 + 2048, 12),                 # Identifier2B; measurementDeltaTime 0 (-2048..2047)
        (0, 1), (x_cm + 131072, 18), (4095, 12), (y_cm + 131072, 18), (4095, 12),  # z absent; x, y unavailable conf.
        (1, 1), (0, 1), (vx + 16383, 15), (126, 7), (vy + 16383, 15), (126, 7),    # cartesianVelocity, z absent
        (1, 1), (0, 1), (ax + 160, 9), (102, 7), (ay + 160, 9), (102, 7),          # cartesianAcceleration
        (0, 2), (angle, 12), (126, 7),             # zAngle only (0..3601), confidence unavailable (1..127)
        (width_dm - 1, 8), (31, 5), (length_dm - 1, 8), (31, 5),                   # dimensions Y, X (1..256), (1..32)
        (0, 11),                                   # objectAge 0 ms (0..2047)
        (0, 1), (0, 7), (1, 8),                    # sensorIdList: extension bit, one id (1..128), sensor 1
        (0, 3), *cls_bits, (100, 7),               # one class (1..8), its confidence unavailable (1..101)
    ]


def test_a_cpm_with_two_objects_is_the_bits_of_the_standard_worked_out_by_hand():
    frame = _frame([_car(7, 12.34, -5.67, 0.0, 10.0, a=1.0),
                    {**_car(70000, -100.0, 250.0, math.pi / 2, 1.5), "length": 0.5, "width": 0.5,
                     "cls": CLASS_PEDESTRIAN}])
    cpm, = CpmService(SITE, CpmSettings(station_id=9)).update(T, frame)
    car = _object_bits(7, 1234, -567, 1000, 0, 10, 0, 0, 45, 18, [(0, 1), (0, 2), (5, 4)])   # vehicleSubClass 5
    # A pedestrian: vruSubClass (CHOICE of 4 with extension), pedestrian (CHOICE of 4 with extension), sub-profile
    # unavailable (ENUMERATED of 5 values: index 0 in 3 bits).
    walker = _object_bits(70000 % 65536, -10000, 25000, 0, 150, 0, 0, 900, 5, 5,
                          [(0, 1), (1, 2), (0, 1), (0, 2), (0, 3)])
    objects = _bits([(0, 1), (2, 8), (0, 1), (2, 8), *car, *walker])   # container: count 2, list (0..255, ...)
    sensor = _bits([(0, 1), (0, 7),              # one SensorInformation (1..128, ...)
                    (0, 1), (0b10, 2), (1, 8), (12, 5),   # shape present, confidence absent; id 1, localAggregation
                    (0, 1), (1, 3), (0, 2), (1500, 12),   # Shape: circular (6 of, extensible); 150 m in 0.1 m
                    (1, 1)])                               # shadowingApplies
    rsu = _bits([(0, 1), (0, 1)])                # extension bit, mapReference absent
    lat0, lon0 = units.degrees_to_etsi(SITE.lat), units.degrees_to_etsi(SITE.lon)
    wrapped = [field for cid, data in ((2, rsu), (3, sensor), (5, objects))
               for field in ((cid - 1, 4), (len(data), 8), (int.from_bytes(data, "big"), 8 * len(data)))]
    expected = _bits([
        (2, 8), (14, 8), (9, 32),                 # ItsPduHeader: version 2, messageId cpm, station 9
        (0, 1), (0, 1), (0, 2),                   # CpmPayload and ManagementContainer extension bits, 2 OPTIONALs
        (units.timestamp_its(T), 42),
        (lat0 + 900000000, 31), (lon0 + 1800000000, 32), (4095, 12), (4095, 12), (3601, 12), (900001, 20), (15, 4),
        (0, 1), (2, 3),                           # three containers (1..8, ...)
        *wrapped,
    ])
    assert cpm.uper == expected
    assert codec.header(expected) == {"protocolVersion": 2, "messageID": 14, "stationID": 9}
    assert (cpm.segment, cpm.segments, cpm.object_ids) == (1, 1, (7, 70000))


def _states(frames: list[tuple[float, VehicleFrame]], settings: CpmSettings | None = None
            ) -> list[tuple[float, tuple[int, ...], bool]]:
    """(t, object ids, with the sensor container) of each CPM sent for the frames."""
    service = CpmService(SITE, settings or CpmSettings(station_id=1))
    out = []
    for t, frame in frames:
        for cpm in service.update(t, frame):
            out.append((round(t - T, 3), cpm.object_ids, 3 in _decoded(cpm.uper)[1]))
    return out


def test_objects_are_included_when_new_moved_4_m_changed_speed_or_heading_or_after_1_s():
    """Frames every 0.1 s: a car standing still (1), one at 10 m/s (2: 1 m a frame), one whose speed steps by
    0.6 m/s at 0.3 s (3) and one that turns by 5 degrees at 0.6 s and by 3 degrees at 0.7 s (4)."""
    frames = []
    for k in range(16):
        frames.append((T + 0.1 * k, _frame([
            _car(1, 0.0, v=0.0), _car(2, float(k), 5.0),
            _car(3, 0.0, 10.0, v=0.0 if k < 3 else 0.6),
            _car(4, 0.0, 20.0, yaw=math.radians(5.0 if 6 <= k < 7 else 8.0 if k >= 7 else 0.0), v=0.0)])))
    sent = {t: ids for t, ids, _ in _states(frames)}
    assert sent[0.0] == (1, 2, 3, 4)                      # all new
    assert sent[0.3] == (3,)                               # speed +0.6 m/s (> 0.5)
    assert sent[0.5] == (2,)                               # 5 m moved since 0.0 (> 4 m; 4 m at 0.4 is not more)
    assert sent[0.6] == (4,)                               # turned 5 degrees (> 4); 3 more at 0.7 are not
    assert sent[1.0] == (1, 2)                             # 1: 1 s since 0.0 (the longest unsent first); 2: 5 m
    assert sent[1.3] == (3,) and sent[1.5] == (2,)         # 3: 1 s since 0.3; 2: 5 m since 1.0 (4 is due at 1.6)
    assert set(sent) == {0.0, 0.3, 0.5, 0.6, 1.0, 1.3, 1.5}, sent


def test_cpms_keep_their_interval_and_send_the_sensor_information_once_a_second():
    frames = [(T + 0.05 * k, _frame([_car(1, 30.0 * 0.05 * k)])) for k in range(61)]     # 1.5 m a frame at 20 Hz
    sent = _states(frames, CpmSettings(station_id=1, interval_s=0.2))
    times = [t for t, _, _ in sent]
    assert np.all(np.diff(times) >= 0.2 - 1e-9) and times[0] == 0.0
    assert [t for t, _, sensor in sent if sensor] == [0.0, 1.0, 2.0, 3.0]
    # Nothing due and no sensor information due: no CPM (the car stands still from 0 on, one object due a second).
    still = _states([(T + 0.1 * k, _frame([_car(1, 0.0, v=0.0)])) for k in range(25)])
    assert [t for t, _, _ in still] == [0.0, 1.0, 2.0]
    # A refused setting is one line: T_GenCpm is 0.1-1 s.
    with pytest.raises(V2XError, match=re.escape("cpm_interval must be within 0.1-1.0 s")):
        CpmSettings(station_id=1, interval_s=5.0)


def test_a_cpm_longer_than_max_bytes_is_segmented_within_8_segments_and_the_rest_waits():
    rng = np.random.default_rng(3)
    n = 300
    rows = [_car(i, float(x), float(y), float(h), float(v)) for i, x, y, h, v in
            zip(range(1, n + 1), rng.uniform(-900, 900, n), rng.uniform(-900, 900, n), rng.uniform(-3, 3, n),
                rng.uniform(0, 30, n), strict=True)]
    service = CpmService(SITE, CpmSettings(station_id=1, max_bytes=1000))
    first = service.update(T, _frame(rows))
    assert len(first) == 8 and all(len(c.uper) <= 1000 for c in first)
    infos = [_decoded(c.uper)[0]["payload"]["managementContainer"]["segmentationInfo"] for c in first]
    assert infos == [{"totalMsgNo": 8, "thisMsgNo": k} for k in range(1, 9)]
    carried = [i for c in first for i in c.object_ids]
    assert len(carried) == len(set(carried)) == service.sent["objects"] < n
    assert service.sent["objects_over_segment_limit"] == n - len(carried)
    for c in first:                 # each segment complete on its own: the objects it names, all 300 counted
        objects = _decoded(c.uper)[1][5]
        assert [o["objectId"] for o in objects["perceivedObjects"]] == list(c.object_ids)
        assert objects["numberOfPerceivedObjects"] == 255
    # The objects left out are the first of the next CPM (never included before the others).
    second = service.update(T + 0.1, _frame(rows))
    left = set(range(1, n + 1)) - set(carried)
    assert set(second[0].object_ids) <= left and left <= {i for c in second for i in c.object_ids}


@settings(max_examples=200, deadline=None)
@given(st.floats(-2000, 2000), st.floats(-2000, 2000), st.floats(-10, 10), st.floats(0, 300), st.floats(-50, 50),
       st.floats(0.01, 60), st.floats(0.01, 10), st.sampled_from([CLASS_UNKNOWN, CLASS_CAR, CLASS_TRUCK,
                                                                    CLASS_PEDESTRIAN, CLASS_BICYCLE, 3]),
       st.floats(0, 1e6))
def test_every_value_is_sent_within_its_type_never_refused(x, y, yaw, v, a, length, width, cls, age):
    """Any object a frame can hold encodes (out-of-range values at the type's out-of-range value): the encoder
    checks every constraint of the modules."""
    value = object_value(123456, x, y, yaw, v, a, length, width, cls, age)
    if abs(x) * 100 <= 131070 and abs(y) * 100 <= 131070:       # farther: left out by the service (below)
        back = codec.decode("PerceivedObject", codec.encode("PerceivedObject", value, CPM_DIR), CPM_DIR)
        assert back["objectId"] == 123456 % 65536 and 0 <= back["objectAge"] <= 1500
        vx = back["velocity"][1]["xVelocity"]["value"]
        assert vx == max(min(round(v * math.cos(yaw) * 100), 16382), -16383)
        assert back["objectDimensionX"]["value"] == max(min(round(length * 10), 255), 1)


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 40), st.integers(0, 2**32 - 1), st.integers(0, 300))
def test_the_numpy_bits_of_the_objects_are_asn1tools_encoding(n, seed, extra):
    """The service's path (cpm_objects.object_bits, all objects at once) against the reference (asn1tools on
    the modules of asn1/cpm), on random objects of every class, any subset, any total count."""
    from drs_ros.v2x.cpm_objects import container_bytes, container_value, object_bits, object_values, quantise

    rng = np.random.default_rng(seed)
    q = quantise(rng.integers(0, 2**32, n), rng.uniform(-1310, 1310, n), rng.uniform(-1310, 1310, n),
                 rng.uniform(-10, 10, n), rng.uniform(0, 300, n), rng.uniform(-30, 30, n), rng.uniform(0.01, 40, n),
                 rng.uniform(0.01, 5, n), rng.integers(0, 6, n), rng.uniform(0, 5000, n))
    rows = sorted(rng.choice(n, rng.integers(0, n + 1), replace=False).tolist()) if n else []
    values = object_values(q)
    assert container_bytes(object_bits(q), rows, n + extra) == container_value([values[k] for k in rows], n + extra)


def test_objects_beyond_the_coordinates_range_are_left_out_and_counted():
    service = CpmService(SITE, CpmSettings(station_id=1))
    cpm, = service.update(T, _frame([_car(1, 1310.0), _car(2, 1311.0), _car(3, 0.0, -1400.0)]))
    assert cpm.object_ids == (1,) and service.sent["objects_out_of_range"] == 2


def _received(cpms, receiver: CpmReceiver, now_ms: int) -> list[str]:
    return [receiver.receive(c if isinstance(c, bytes) else c.uper, now_ms) for c in cpms]


def test_a_received_cpm_gives_the_objects_it_was_made_of():
    rows = [_car(i, 20.0 * i - 500.0, 3.0 * i, 0.1 * i, 1.0 * i, a=0.5) for i in range(1, 41)]
    rows[3]["cls"], rows[4]["cls"], rows[5]["cls"] = CLASS_PEDESTRIAN, CLASS_BICYCLE, CLASS_TRUCK
    frame = _frame(rows)
    cpms = CpmService(SITE, CpmSettings(station_id=5, max_bytes=400)).update(T, frame)
    now = units.timestamp_its(T)
    receiver = CpmReceiver(SITE)
    assert len(cpms) > 1 and _received(cpms, receiver, now) == ["pending"] * (len(cpms) - 1) + ["accepted"]
    back = receiver.frame(now, np.zeros(0, np.uint32))
    assert len(back) == len(frame) and (back.id >> 16 == 1).all() and ((back.id & 0xFFFF) == frame.id).all()
    # Quantisation: 0.01 m, 0.01 m/s per component, 0.1 degree, 0.1 m/s^2 per component, 0.1 m.
    assert np.abs(back.x - frame.x).max() <= 0.0051 and np.abs(back.y - frame.y).max() <= 0.0051
    assert np.abs(back.v - frame.v).max() <= 0.0075
    assert np.abs(np.remainder(back.yaw - frame.yaw + np.pi, 2 * np.pi) - np.pi).max() <= math.radians(0.05) + 1e-9
    assert np.abs(back.a - frame.a).max() <= 0.075 and np.allclose(back.length, 4.5) and np.allclose(back.width, 1.8)
    assert back.cls.tolist() == frame.cls.tolist()


def _cpm_value(objects: list[dict], total: int | None = None, ref_ms: int | None = None, station: int = 5,
               segmentation: tuple[int, int] | None = None, version: int = 2) -> bytes:
    management = {"referenceTime": units.timestamp_its(T) if ref_ms is None else ref_ms,
                  "referencePosition": codec.reference_position(SITE.lat, SITE.lon)}
    if segmentation:
        management["segmentationInfo"] = {"totalMsgNo": segmentation[0], "thisMsgNo": segmentation[1]}
    container = codec.encode("PerceivedObjectContainer", {
        "numberOfPerceivedObjects": len(objects) if total is None else total, "perceivedObjects": objects}, CPM_DIR)
    return codec.encode(PDU, {"header": {"protocolVersion": version, "messageId": 14, "stationId": station},
                              "payload": {"managementContainer": management,
                                          "cpmContainers": [{"containerId": 5, "containerData": container}]}},
                        CPM_DIR)


def test_bad_cpms_are_refused_and_counted_and_nothing_crashes():
    now = units.timestamp_its(T)
    one = object_value(1, 10.0, 0.0, 0.0, 10.0, 0.0, 4.5, 1.8, CLASS_CAR, 0.0)
    receiver = CpmReceiver(SITE, timeout_s=1.0)
    no_id = {k: v for k, v in one.items() if k != "objectId"}
    moped = {**one, "classification": [{"objectClass": ("vehicleSubClass", 3), "confidence": 101}]}
    cases = [
        (b"\x02\x0e\x00", "undecodable"),
        (_cpm_value([one], version=1), "unsupported_version"),
        (_cpm_value([one], ref_ms=now - 5000), "generation_time_off"),
        (_cpm_value([one, one], total=1), "impossible_object_count"),
        (_cpm_value([no_id]), "object_without_id"),
        (_cpm_value([moped], station=6), "unknown_class"),
        (_cpm_value([one], segmentation=(2, 3), station=7), "impossible_segmentation"),
        (_cpm_value([one]), "accepted"),
        (_cpm_value([one]), "duplicate"),
        (_cpm_value([one], ref_ms=now + 20), "too_frequent"),           # a flood: 20 ms after the last
        (_cpm_value([one], ref_ms=now - 200), "out_of_order"),
    ]
    assert [receiver.receive(data, now) for data, _ in cases] == [want for _, want in cases]
    # Objects far outside the relevance area: the CPM is taken, those objects are not kept.
    far = object_value(2, 1200.0, 0.0, 0.0, 10.0, 0.0, 4.5, 1.8, CLASS_CAR, 0.0)
    assert receiver.receive(_cpm_value([one, far], station=8), now) == "accepted"
    assert receiver.counts["objects_out_of_area"] == 1
    # A segmentation that never completes: held, then dropped once older than the timeout; its objects never count.
    assert receiver.receive(_cpm_value([{**one, "objectId": 9}], station=11, segmentation=(3, 1)), now) == "pending"
    assert len(receiver.frame(now, np.zeros(0, np.uint32))) == 2                 # stations 5 and 8: one each
    assert len(receiver.frame(now + 1500, np.zeros(0, np.uint32))) == 0
    assert receiver.counts["segmentation_incomplete"] == 1
    # An object whose id in the bridge's frame is a CAM station's is left out, counted: station 12 is the third
    # sender taken (5, 8, then 12: the incomplete one never was), its object 1 is 3 << 16 | 1.
    assert receiver.receive(_cpm_value([one], station=12, ref_ms=now + 2000), now + 2000) == "accepted"
    assert receiver.frame(now + 2000, np.zeros(0, np.uint32)).id.tolist() == [3 << 16 | 1]
    assert len(receiver.frame(now + 2000, np.array([3 << 16 | 1], np.uint32))) == 0
    assert receiver.counts["objects_id_taken"] == 1


def _drs_bag(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drs_ros.cli.bag", *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def test_replay_writes_the_cpms_of_the_bags_objects(tmp_path):
    from test.helpers import sumo_conflict_window

    frames = sumo_conflict_window(tmp_path / "bag", 40.0, 46.0)
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "out", "--v2x-origin", f"{SITE.lat},{SITE.lon}",
                   "--cpm-interval", "0.5")
    assert res.returncode == 0, res.stderr
    rows = [json.loads(line) for line in (tmp_path / "out" / "cpm.jsonl").read_text().splitlines()]
    # Every 0.5 s of the 6 s (the cars move more than 4 m in 0.5 s: each CPM has objects due), each CPM of ~27
    # cars in 2 segments of at most 1000 bytes.
    times = sorted({r["t"] for r in rows})
    assert frames == 60 and len(times) == 12 and np.allclose(np.diff(times), 0.5)
    assert all(len(bytes.fromhex(r["uper"])) <= 1000 for r in rows)
    assert [r["segment"] for r in rows if r["t"] == times[0]] == list(range(1, rows[0]["segments"] + 1))
    first, _ = _decoded(bytes.fromhex(rows[0]["uper"]))
    assert first["header"]["stationId"] == 1 and "CPMs:" in res.stdout
    # Without the conflict events: the CPMs all the same, no DENMs (they warn of the conflicts), said in one line.
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "plain", "--v2x-origin", f"{SITE.lat},{SITE.lon}",
                   "--cpm-interval", "0.5", "--no-conflicts")
    assert res.returncode == 0 and "no denm.jsonl" in res.stderr, res.stderr
    assert not (tmp_path / "plain" / "denm.jsonl").exists()
    assert (tmp_path / "plain" / "cpm.jsonl").read_text() == (tmp_path / "out" / "cpm.jsonl").read_text()


def _listen_for(port: int, out, last_its: int) -> str:
    return f"$PY -m test.v2x_peer listen-cpm --port {port} --out {out} --until {last_its} --timeout 120 &"


@requires_netns
def test_live_bridge_sends_the_cpms_the_offline_replay_writes(tmp_path):
    """drs_bag play -> v2x_bridge's perceived_objects -> CPMs over UDP on loopback: byte for byte the cpm.jsonl of
    the offline replay of the same bag."""
    from test.helpers import sumo_conflict_window

    bag = tmp_path / "bag"
    sumo_conflict_window(bag, 40.0, 44.0)
    offline = tmp_path / "offline"
    res = _drs_bag("replay", bag, "--out", offline, "--v2x-origin", f"{SITE.lat},{SITE.lon}", "--v2x-station-id", 7)
    assert res.returncode == 0, res.stderr
    expected = [json.loads(line)["uper"] for line in (offline / "cpm.jsonl").read_text().splitlines()]
    last = codec.decode(PDU, bytes.fromhex(expected[-1]), CPM_DIR)["payload"]["managementContainer"]["referenceTime"]
    cam_port, cpm_port = _free_udp_ports(2)
    live = tmp_path / "cpms.txt"
    res = run_in_netns(f"""
{_listen_for(cpm_port, live, last)}
LISTEN=$!
$PY -m drs_ros.ros.v2x_bridge --ros-args -p origin_lat:={SITE.lat} -p origin_lon:={SITE.lon} -p station_id:=7 \
  -p cam_port:={cam_port} -p cpm_destination:=127.0.0.1:{cpm_port} -r perceived_objects:=objects \
  > {tmp_path}/bridge.log 2>&1 &
BRIDGE=$!
while [ ! -f {live}.ready ]; do sleep 0.05; done
$PY -m drs_ros.cli.bag play {bag} --topics /drs/objects --wait-for-subscribers 60
wait $LISTEN
kill -INT $BRIDGE; wait $BRIDGE || {{ echo "bridge failed"; cat {tmp_path}/bridge.log; exit 3; }}
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert live.read_text().split() == expected and len(expected) > 5


def test_the_bridge_takes_cpms_arriving_on_the_cam_socket_as_objects_where_asked():
    from drs_ros.v2x import VehicleState, encode_cam
    from drs_ros.v2x.bridge import PARAMETERS, DenmBridge

    bridge = DenmBridge({**{name: default for name, (default, _) in PARAMETERS.items()},
                         "origin_lat": SITE.lat, "origin_lon": SITE.lon})
    service = CpmService(SITE, CpmSettings(station_id=44))

    def heard(t: float, btp: bool = False) -> list[int]:
        its = units.timestamp_its(t)
        cpm, = service.update(t, _frame([_car(3, 10.0 * (t - T), 4.0)]))
        cam = encode_cam(VehicleState(101, its, 0.0, 0.0, 0.0, 10.0, 0.0), SITE)
        datagrams = [codec.with_btp("cpm", cpm.uper), codec.with_btp("cam", cam)] if btp else [cpm.uper, cam]
        bridge.receive(datagrams, round(t * 1e9))
        return bridge.frame(round(t * 1e9)).id.tolist()

    assert heard(T) == [101] and bridge.counters["cpm_ignored"] == 1          # cpm_objects off: counted, not taken
    bridge.change({"cpm_objects": True})
    assert heard(T + 1.0) == [101, 1 << 16 | 3]                               # the station, then the CPM's object
    bridge.change({"btp_header": True})
    assert heard(T + 2.0, btp=True) == [101, 1 << 16 | 3]                     # behind BTP-B: port 2009 is a CPM
    assert bridge.cpm_receiver.counts["accepted"] == 2 and bridge.receiver.counts["wrong_message_id"] == 0
    _, values = bridge.diagnostics()
    assert values["cpm_in_accepted"] == "2" and values["cpm_ignored"] == "1"
    # A flood: 500 CPMs in one tick; 200 are decoded (refused as too frequent but the first), the rest counted.
    bridge.change({"btp_header": False})
    flood, = service.update(T + 3.0, _frame([_car(3, 30.0, 4.0)]))
    bridge.receive([flood.uper] * 500, round((T + 3.0) * 1e9))
    counts = bridge.cpm_receiver.counts
    assert counts["flood"] == 300 and counts["accepted"] == 3 and counts["duplicate"] == 199
