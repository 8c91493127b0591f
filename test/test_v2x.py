"""V2X: the ASN.1 wire format against encodings worked out by hand, ETSI units and times, CAM -> objects,
the DENM life cycle, every class of bad input, the offline path, and the live bridge on loopback."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.conflicts import Conflict
from drs_ros.v2x import (
    CamReceiver,
    Denm,
    DenmService,
    DenmSettings,
    SiteFrame,
    V2XError,
    VehicleState,
    cam_value,
    codec,
    encode_cam,
    units,
)
from test.netns import requires_netns, run_in_netns
from test.v2x_peer import FOLLOWER, LEADER, SITE, closing_pair

T0 = units.timestamp_its(1797600000.0)        # 2026-12-18, 5 leap seconds after the ITS epoch


def _bits(fields: list[tuple[int, int]]) -> bytes:
    """Fields (value, width) packed MSB first and padded with zeros to whole bytes, as UPER does."""
    text = "".join(format(value, f"0{width}b") for value, width in fields)
    assert all(len(format(v, "b")) <= w for v, w in fields)
    text += "0" * (-len(text) % 8)
    return int(text, 2).to_bytes(len(text) // 8, "big")


def test_a_cam_is_the_bits_of_the_standard_worked_out_by_hand():
    state = VehicleState(7, T0 + 123, 10.0, 5.0, 0.3, 20.0, -1.5, 4.5, 1.8)
    value = cam_value(state, SITE)
    pos = value["cam"]["camParameters"]["basicContainer"]["referencePosition"]
    hf = value["cam"]["camParameters"]["highFrequencyContainer"][1]
    heading = hf["heading"]["headingValue"]
    # Widths from the constraints: (lo..hi) takes ceil(log2(hi - lo + 1)) bits, the value less lo.
    expected = _bits([
        (2, 8), (2, 8), (7, 32),                               # ItsPduHeader: version 2, messageID cam, station
        ((T0 + 123) % 65536, 16),                              # generationDeltaTime (0..65535)
        (0, 1), (0, 2),                                        # CamParameters: extension bit, 2 OPTIONALs absent
        (0, 1), (5, 8),                                        # BasicContainer: extension bit, passengerCar
        (pos["latitude"] + 900000000, 31), (pos["longitude"] + 1800000000, 32),
        (4095, 12), (4095, 12), (3601, 12),                    # confidence ellipse unavailable
        (800001 + 100000, 20), (15, 4),                        # altitude unavailable
        (0, 1), (0, 1),                                        # CHOICE: extension bit, alternative 0 of 2
        (0, 7),                                                # 7 OPTIONALs absent
        (heading, 12), (127 - 1, 7),                           # heading (0..3601), confidence (1..127)
        (2000, 14), (127 - 1, 7),                              # 20 m/s in 0.01 m/s, confidence
        (0, 2),                                                # forward (3 values)
        (45 - 1, 10), (4, 3),                                  # 4.5 m (1..1023), confidence unavailable (5 values)
        (18 - 1, 6),                                           # 1.8 m (1..62)
        (-15 + 160, 9), (102, 7),                              # -1.5 m/s^2 (-160..161), confidence (0..102)
        (1023 + 1023, 11), (7, 3),                             # curvature unavailable
        (0, 1), (2, 2),                                        # calculation mode: extension bit, unavailable
        (32767 + 32766, 16), (8, 4),                           # yaw rate unavailable
    ])
    assert encode_cam(state, SITE) == expected
    assert heading == round((90 - math.degrees(0.3)) * 10)
    assert codec.header(expected) == {"protocolVersion": 2, "messageID": 2, "stationID": 7}


def test_a_denm_cancellation_is_the_bits_of_the_standard_worked_out_by_hand():
    service = DenmService(SITE, DenmSettings(station_id=9, transmission_interval=0.5))
    ev = _conflict(max_level=3)
    new, = service.update(1797600000.0, [ev], [], {FOLLOWER: (0.0, 0.0)})
    cancel, = service.update(1797600000.1, [], [_closed(ev)], {FOLLOWER: (0.0, 0.0)})
    detect, ref = units.timestamp_its(1797600000.0), units.timestamp_its(1797600000.1)
    lat0, lon0 = units.degrees_to_etsi(SITE.lat), units.degrees_to_etsi(SITE.lon)
    expected = _bits([
        (2, 8), (1, 8), (9, 32),                               # header: version 2, messageID denm, station 9
        (0, 3),                                                # situation, location, alacarte absent
        (0, 1),                                                # ManagementContainer extension bit
        (1, 1), (1, 1), (1, 1), (1, 1), (1, 1),                # termination, relevance x2, validity, interval
        (9, 32), (0, 16),                                      # actionID: station 9, sequence 0
        (detect, 42), (ref, 42),                               # TimestampIts (0..4398046511103): 42 bits
        (0, 1),                                                # isCancellation (2 values)
        (lat0 + 900000000, 31), (lon0 + 1800000000, 32), (4095, 12), (4095, 12), (3601, 12), (900001, 20), (15, 4),
        (2, 3), (1, 2),                                        # lessThan200m (8 values), upstreamTraffic (4)
        (2, 17),                                               # validity 2 s (0..86400)
        (500 - 1, 14),                                         # transmissionInterval 500 ms (1..10000)
        (15, 8),                                               # stationType roadSideUnit
    ])
    assert cancel.uper == expected
    assert new.action == "new" and cancel.action == "cancel" and new.sequence == cancel.sequence == 0


def _location(denm: Denm) -> dict:
    return codec.decode("DENM", denm.uper)["denm"]["location"]


def test_a_denm_carries_the_egos_trace_speed_and_heading_within_the_standards_limits():
    """The ego drives north-east at 10 m/s for 6 s of 10 Hz frames: the update's trace rebuilds its positions of
    the last 5 s every 0.5 s to within the units' quantisation, and its speed and heading are the ego's."""
    service = DenmService(SITE, DenmSettings(station_id=9, transmission_interval=1.0))
    ev = _conflict(max_level=3)
    heading = math.radians(30.0)                          # ENU: 30 degrees north of east = 60 degrees from north
    path = {}
    sent = []
    for k in range(61):
        t = 1797600000.0 + 0.1 * k
        path[round(0.1 * k, 1)] = (10.0 * 0.1 * k * math.cos(heading), 10.0 * 0.1 * k * math.sin(heading))
        sent += service.update(t, [ev], [], {FOLLOWER: path[round(0.1 * k, 1)], LEADER: (500.0, 0.0)})
    last = sent[-1]
    assert [d.action for d in sent] == ["new"] + ["update"] * 6 and last.t == pytest.approx(1797600006.0)
    loc = _location(last)
    assert loc["eventSpeed"] == {"speedValue": 1000, "speedConfidence": 127}              # 10 m/s, unmeasured
    assert loc["eventPositionHeading"] == {"headingValue": 600, "headingConfidence": 127}
    (points,) = loc["traces"]
    assert len(points) == 10 and all(p["pathDeltaTime"] == 50 for p in points)          # 0.5 s each, 10 ms units
    # Rebuilt from the event position, point by point, as a receiver does.
    lat, lon = (units.degrees_to_etsi(float(c)) for c in SITE.to_geodetic(*path[6.0]))
    for k, point in enumerate(points, start=1):
        lat, lon = lat + point["pathPosition"]["deltaLatitude"], lon + point["pathPosition"]["deltaLongitude"]
        assert point["pathPosition"]["deltaAltitude"] == 12800                       # unavailable
        x, y = SITE.to_local(lat / 1e7, lon / 1e7)
        expected = path[round(6.0 - 0.5 * k, 1)]
        assert math.hypot(float(x) - expected[0], float(y) - expected[1]) < 0.02
    # The first DENM had no past yet: an empty trace and no motion.
    assert _location(sent[0]) == {"traces": [[]]}


def test_a_standing_ego_has_speed_zero_no_heading_and_a_jump_ends_its_trace():
    service = DenmService(SITE, DenmSettings(station_id=9, transmission_interval=0.5))
    ev = _conflict(max_level=3)
    sent = []
    for k in range(21):
        # Standing at 0 for 1 s, at 2000 m before that (a step beyond DeltaLongitude's 131071 units).
        x = 0.0 if k >= 10 else 2000.0
        sent += service.update(1797600000.0 + 0.1 * k, [ev], [], {FOLLOWER: (x, 0.0)})
    loc = _location(sent[-1])
    assert loc["eventSpeed"]["speedValue"] == 0 and "eventPositionHeading" not in loc
    (points,) = loc["traces"]
    assert len(points) == 2 and all(p["pathPosition"]["deltaLongitude"] == 0 for p in points)


def test_timestamp_its_counts_the_leap_seconds_and_generation_time_wraps():
    assert units.timestamp_its(1167609600.0) == 94694401000            # the standard's example: 2007-01-01
    assert units.timestamp_its(units.ITS_EPOCH_UNIX_S) == 0
    assert units.timestamp_its(1483228800.0) - units.timestamp_its(1483228799.0) == 2000   # the 2016 leap second
    assert units.timestamp_its(1797600000.0) == (1797600000 - 1072915200 + 5) * 1000
    for unix in (1167609600.0, 1483228800.5, 1797600000.25):
        assert units.unix_time(units.timestamp_its(unix)) == pytest.approx(unix, abs=1e-6)
    assert units.generation_delta_time(65536 * 7 + 5) == 5
    assert units.generation_time(65530, 65536 * 3 + 4) == 65536 * 2 + 65530     # sent before the wrap
    assert units.generation_time(3, 65536 * 3 + 65534) == 65536 * 4 + 3         # sender's clock a little ahead
    assert units.generation_time(100, 65536 + 120) == 65536 + 100


def test_etsi_units_round_and_clamp():
    assert units.heading_to_etsi(0.0) == 900 and units.heading_to_etsi(math.pi / 2) == 0
    assert units.heading_to_etsi(-math.pi / 2) == 1800 and units.heading_to_etsi(math.pi) == 2700
    assert units.heading_from_etsi(900) == pytest.approx(0.0)
    assert units.speed_to_etsi(12.345) == 1234 and units.speed_to_etsi(500.0) == 16382
    assert units.length_to_etsi(4.46) == 45 and units.length_to_etsi(150.0) == 1022
    assert units.width_to_etsi(10.0) == 61 and units.acceleration_to_etsi(-30.0) == -160


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-2000, 2000), y=st.floats(-2000, 2000), yaw=st.floats(-math.pi, math.pi),
       v=st.floats(0, 60), a=st.floats(-9, 4), length=st.integers(20, 180), width=st.integers(12, 26))
def test_cam_to_objects_keeps_positions_within_their_quantisation(x, y, yaw, v, a, length, width):
    # Lengths in whole decimetres: the centroid is half the CAM's (0.1 m) length behind its front. The position
    # error is what the CAM's units leave: latitude and longitude in 1e-7 degrees (half a step is at most 0.56 cm
    # north and 0.56 cm cos(lat) east, with an earth radius of at most 6,400 km), and the front-to-centroid offset
    # L/2 turned by up to half a heading step (0.05 degrees): 1.0 cm for a 4.5 m car, 1.6 cm for an 18 m truck
    # (hypothesis found 1.18 cm at 15.1 m, over the centimetre this test asked before).
    state = VehicleState(42, T0, x, y, yaw, v, a, length / 10, width / 10)
    receiver = CamReceiver(SITE)
    assert receiver.receive(encode_cam(state, SITE), T0 + 20) == "accepted"
    frame = receiver.frame(T0)
    assert len(frame) == 1 and int(frame.id[0]) == 42
    half_step = 0.5e-7 * math.pi / 180 * 6.4e6
    bound = math.hypot(half_step, half_step) + (length / 20) * math.radians(0.05) + 1e-4
    assert math.hypot(frame.x[0] - x, frame.y[0] - y) <= bound
    assert abs(frame.v[0] - v) <= 0.005 + 1e-9 and abs(frame.a[0] - a) <= 0.05 + 1e-9
    assert abs(math.remainder(frame.yaw[0] - yaw, 2 * math.pi)) <= math.radians(0.05) + 1e-9
    assert frame.length[0] == pytest.approx(length / 10) and frame.width[0] == pytest.approx(width / 10)


def test_the_frame_moves_stations_on_to_its_time_and_drops_the_silent():
    receiver = CamReceiver(SITE, cam_timeout=1.0)
    receiver.receive(encode_cam(VehicleState(1, T0, 0.0, 0.0, 0.0, 10.0, 0.0), SITE), T0)
    frame = receiver.frame(T0 + 500)
    assert frame.x[0] == pytest.approx(5.0, abs=0.01)
    assert len(receiver.frame(T0 + 1001)) == 0 and receiver.counts["stale"] == 1
    back = CamReceiver(SITE)
    back.receive(encode_cam(VehicleState(2, T0, 0.0, 0.0, 0.0, -2.0, 0.5), SITE), T0)
    f = back.frame(T0)          # backing up: an object heading the way it moves
    assert f.v[0] == pytest.approx(2.0) and abs(abs(f.yaw[0]) - math.pi) < 1e-3 and f.a[0] == pytest.approx(-0.5)


def _cam(**changes) -> bytes:
    """A CAM of station 5 at T0 with parts of its value replaced (paths as dotted keys)."""
    value = cam_value(VehicleState(5, T0, 0.0, 0.0, 0.0, 10.0, 0.0), SITE)
    for path, new in changes.items():
        node = value
        keys = path.split(".")
        for key in keys[:-1]:
            node = node[key][1] if isinstance(node[key], tuple) else node[key]
        node[keys[-1]] = new
    return codec.encode("CAM", value)


HF = "cam.camParameters.highFrequencyContainer"
POSITION = "cam.camParameters.basicContainer.referencePosition"


def test_every_class_of_bad_input_is_refused_and_counted():
    receiver = CamReceiver(SITE, max_stations=3, max_per_call=50)
    denm = DenmService(SITE, DenmSettings(1)).update(1797600000.0, [_conflict(3)], [], {})[0].uper
    rsu = cam_value(VehicleState(6, T0, 0.0, 0.0, 0.0, 0.0, 0.0), SITE)
    rsu["cam"]["camParameters"]["highFrequencyContainer"] = ("rsuContainerHighFrequency", {})
    cases = {
        "undecodable": b"\x02\x02\x00",
        "wrong_message_id": denm,
        "unsupported_version": _cam(**{"header.protocolVersion": 1}),
        "not_a_vehicle": codec.encode("CAM", rsu),
        "unavailable_position": _cam(**{f"{POSITION}.latitude": 900000001}),
        "unavailable_heading": _cam(**{f"{HF}.heading.headingValue": 3601}),
        "unavailable_speed": _cam(**{f"{HF}.speed.speedValue": 16383}),
    }
    for reason, datagram in cases.items():
        assert receiver.receive(datagram, T0) == reason, reason
    assert receiver.stations == 0          # never an object from any of them

    good = _cam()
    assert receiver.receive(good, T0) == "accepted"
    assert receiver.receive(good, T0) == "duplicate"
    state = VehicleState(5, T0 - 100, -1.0, 0.0, 0.0, 10.0, 0.0)
    assert receiver.receive(encode_cam(state, SITE), T0) == "out_of_order"
    assert receiver.receive(encode_cam(VehicleState(5, T0 + 20, 0.2, 0.0, 0.0, 10.0, 0.0), SITE), T0) == \
        "too_frequent"
    assert receiver.receive(encode_cam(VehicleState(5, T0 + 100, 60.0, 0.0, 0.0, 10.0, 0.0), SITE), T0) == \
        "position_jump"
    assert float(receiver.frame(T0).x[0]) == pytest.approx(0.0, abs=0.01)     # the refused CAMs changed nothing
    for sid in (7, 8):
        assert receiver.receive(encode_cam(VehicleState(sid, T0, 10.0 * sid, 0.0, 0.0, 0.0, 0.0), SITE), T0) == \
            "accepted"
    assert receiver.receive(encode_cam(VehicleState(9, T0, 99.0, 0.0, 0.0, 0.0, 0.0), SITE), T0) == \
        "too_many_stations"
    receiver.receive_many([good] * 80, T0)
    assert receiver.counts["flood"] == 30 and receiver.counts["duplicate"] == 51
    for reason in (*cases, "duplicate", "out_of_order", "too_frequent", "position_jump", "too_many_stations",
                   "flood"):
        assert receiver.counts[reason] >= 1, reason


def test_unavailable_size_and_acceleration_are_never_read_as_values():
    receiver = CamReceiver(SITE)
    sized = _cam(**{f"{HF}.vehicleLength.vehicleLengthValue": 1023, f"{HF}.vehicleWidth": 62})
    receiver.receive(sized, T0)
    assert receiver.counts["size_assumed"] == 1
    frame = receiver.frame(T0)
    assert frame.length[0] == pytest.approx(4.5) and frame.width[0] == pytest.approx(1.8)
    no_accel = CamReceiver(SITE)
    for k, v in enumerate((10.0, 11.0)):
        no_accel.receive(encode_cam(VehicleState(3, T0 + 500 * k, 5.0 * k, 0.0, 0.0, v, math.nan), SITE), T0 + 500 * k)
        if k == 0:
            assert len(no_accel.frame(T0)) == 0        # no acceleration yet: not an object
    assert no_accel.frame(T0 + 500).a[0] == pytest.approx(2.0)       # (11 - 10) / 0.5 s
    assert no_accel.counts["acceleration_from_speed"] == 1


def test_btp_headers_are_stripped_and_checked():
    cam = _cam()
    receiver = CamReceiver(SITE, btp_header=True)
    assert receiver.receive(codec.with_btp("cam", cam), T0) == "accepted"
    assert codec.with_btp("cam", cam)[:4] == bytes([0x07, 0xD1, 0, 0])           # port 2001
    assert receiver.receive(codec.with_btp("denm", cam), T0) == "undecodable"
    assert receiver.receive(b"\x07", T0) == "undecodable"


def _conflict(max_level: int, ego: int = FOLLOWER, foe: int = LEADER, kind: str = "rear_end") -> Conflict:
    return Conflict(ego, foe, 1797600000.0, type=kind, max_level=max_level, ego_x=1.0, ego_y=2.0)


def _closed(ev: Conflict) -> Conflict:
    ev.end_reason = "clear"
    return ev


def test_the_denm_life_cycle_new_updates_cancellation_one_action_id_per_conflict():
    service = DenmService(SITE, DenmSettings(station_id=77, min_level=3, transmission_interval=0.3))
    t = 1797600000.0
    low = _conflict(2)
    assert service.update(t, [low], [], {}) == []                         # below denm_min_level: silent
    crossing = _conflict(3, 201, 202, "crossing")
    pedestrian = _conflict(3, 301, 302, "pedestrian")
    sent = []
    for k in range(1, 8):
        low.max_level = 3 if k >= 2 else 2
        sent += service.update(t + 0.1 * k, [low, crossing, pedestrian], [],
                               {FOLLOWER: (3.0 + k, 0.0), 201: (50.0, 50.0), 301: (-40.0, 20.0)})
    sent += service.update(t + 0.8, [crossing], [_closed(low), _closed(pedestrian)], {FOLLOWER: (9.0, 0.0)})
    sent += service.update(t + 0.9, [], [], {})                            # gone without a close: cancelled
    by_pair: dict = {}
    for d in sent:
        by_pair.setdefault((d.ego_id, d.foe_id), []).append(d)
    for pair, denms in by_pair.items():
        assert next(d.action for d in denms) == "new" and denms[-1].action == "cancel", pair
        assert set(d.action for d in denms[1:-1]) == {"update"}
        assert len({d.sequence for d in denms}) == 1                       # one actionID per conflict
        gaps = np.diff([d.t for d in denms[:-1]])
        assert np.all(gaps >= 0.3 - 1e-6)
    assert by_pair[(201, 202)][0].sequence == 0 and by_pair[(301, 302)][0].sequence == 1
    assert by_pair[(FOLLOWER, LEADER)][0].sequence == 2
    decoded = [codec.decode("DENM", d.uper)["denm"] for d in by_pair[(FOLLOWER, LEADER)]]
    first = decoded[0]
    assert first["situation"]["eventType"] == {"causeCode": 97, "subCauseCode": 1}
    assert first["management"]["actionID"] == {"originatingStationID": 77, "sequenceNumber": 2}
    assert first["management"]["stationType"] == 15 and first["management"]["relevanceDistance"] == "lessThan200m"
    assert first["management"]["relevanceTrafficDirection"] == "upstreamTraffic"
    lat, lon = SITE.to_geodetic(5.0, 0.0)                                  # the ego's position at its new DENM
    assert first["management"]["eventPosition"]["latitude"] == units.degrees_to_etsi(float(lat))
    assert first["management"]["eventPosition"]["longitude"] == units.degrees_to_etsi(float(lon))
    assert decoded[-1]["management"]["termination"] == "isCancellation" and "situation" not in decoded[-1]
    crossing_denm = codec.decode("DENM", by_pair[(201, 202)][0].uper)["denm"]
    assert crossing_denm["situation"]["eventType"]["subCauseCode"] == 2
    assert crossing_denm["management"]["relevanceTrafficDirection"] == "allTrafficDirections"
    vru_denm = codec.decode("DENM", by_pair[(301, 302)][0].uper)["denm"]     # vulnerableRoadUser (4)
    assert vru_denm["situation"]["eventType"] == {"causeCode": 97, "subCauseCode": 4}
    assert vru_denm["management"]["relevanceTrafficDirection"] == "allTrafficDirections"
    assert service.active == 0


def test_settings_and_origins_are_checked_in_words():
    with pytest.raises(V2XError, match="denm_min_level"):
        DenmSettings(1, min_level=0)
    with pytest.raises(V2XError, match="LAT,LON"):
        SiteFrame.parse("48.1")
    with pytest.raises(V2XError, match="latitude"):
        SiteFrame(95.0, 0.0)


def _write_cam_log(path, seconds: float = 9.0, t0: float = 1797600000.0, hole: tuple[float, float] = (0.0, 0.0)
                   ) -> None:
    """The CAMs of :func:`closing_pair` at 10 Hz for ``seconds``, none heard within ``hole`` (from, to: s)."""
    lines = []
    for k in range(int(seconds * 10)):
        t = 0.1 * k
        if hole[0] <= t < hole[1]:
            continue
        for state in closing_pair(t, units.timestamp_its(t0 + t)):
            lines.append(json.dumps({"t": round(t0 + t + 0.02, 3), "uper": encode_cam(state, SITE).hex()}))
    path.write_text("\n".join(lines) + "\n")


def _drs_bag(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drs_ros.cli.bag", *map(str, args)], capture_output=True, text=True,
                          timeout=300)


ORIGIN = f"{SITE.lat},{SITE.lon}"


def test_a_cam_log_converts_and_replays_into_the_denms_of_its_conflict(tmp_path):
    log = tmp_path / "cam.jsonl"
    _write_cam_log(log)
    res = _drs_bag("convert", "--format", "cam", log, "--out", tmp_path / "bag")
    assert res.returncode == 1 and "--v2x-origin" in res.stderr and "Traceback" not in res.stderr
    res = _drs_bag("convert", "--format", "cam", log, "--v2x-origin", ORIGIN, "--out", tmp_path / "bag")
    assert res.returncode == 0, res.stderr
    assert "accepted: 180" in res.stdout
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "replay", "--v2x-origin", ORIGIN)
    assert res.returncode == 0, res.stderr
    rows = [json.loads(line) for line in (tmp_path / "replay" / "denm.jsonl").read_text().splitlines()]
    actions = [r["action"] for r in rows]
    assert actions[0] == "new" and actions[-1] == "cancel" and set(actions[1:-1]) == {"update"}
    assert {(r["ego_id"], r["foe_id"], r["sequence"]) for r in rows} == {(FOLLOWER, LEADER, 0)}
    assert np.all(np.diff([r["t"] for r in rows[:-1]]) >= 1.0 - 1e-6)
    new = codec.decode("DENM", bytes.fromhex(rows[0]["uper"]))["denm"]
    assert new["situation"]["eventType"] == {"causeCode": 97, "subCauseCode": 1}
    pos = new["management"]["eventPosition"]
    x, y = SITE.to_local(pos["latitude"] / 1e7, pos["longitude"] / 1e7)
    follower_x = closing_pair(rows[0]["t"] - 1797600000.0, 0)[0].x
    assert abs(float(x) - follower_x) < 0.05 and abs(float(y)) < 0.05     # the road user at risk, where it is
    assert new["management"]["referenceTime"] == units.timestamp_its(rows[0]["t"])


def test_a_warning_is_cancelled_when_the_input_goes_silent_and_a_new_one_follows(tmp_path):
    """The CAMs stop for 2 s mid-conflict: the objects stop once the stations are older than cam_timeout, and the
    warning is cancelled stale_timeout (0.5 s, risk_node's default) after the last frame, as risk_node ends the
    event (input_lost); the conflict on again after the gap is a new warning."""
    log = tmp_path / "cam.jsonl"
    _write_cam_log(log, seconds=6.0, hole=(2.0, 4.0))
    res = _drs_bag("convert", "--format", "cam", log, "--v2x-origin", ORIGIN, "--out", tmp_path / "bag")
    assert res.returncode == 0, res.stderr
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "replay", "--v2x-origin", ORIGIN)
    assert res.returncode == 0, res.stderr
    rows = [json.loads(line) for line in (tmp_path / "replay" / "denm.jsonl").read_text().splitlines()]
    risk = pd.read_csv(tmp_path / "replay" / "risk.csv")
    times = np.unique(risk.t)
    before = times[times < 1797600000.0 + 3.5].max()        # the last frame before the objects stop
    after = times[times > before].min()
    assert after - before > 1.0
    first = [r for r in rows if r["sequence"] == 0]
    assert first[0]["action"] == "new" and first[-1]["action"] == "cancel"
    assert first[-1]["t"] == pytest.approx(before + 0.5, abs=1e-6)
    cancel = codec.decode("DENM", bytes.fromhex(first[-1]["uper"]))["denm"]["management"]
    assert cancel["termination"] == "isCancellation" and cancel["referenceTime"] == units.timestamp_its(before + 0.5)
    second = [r for r in rows if r["sequence"] == 1]
    assert second and second[0]["action"] == "new" and second[0]["t"] >= after - 1e-6
    events = pd.read_csv(tmp_path / "replay" / "conflicts.csv")
    assert "input_lost" in set(events.end_reason)


def test_replay_with_a_cam_log_fuses_the_stations_with_the_objects(tmp_path):
    """The bag's objects are the vehicles the CAMs describe (a bag converted from the same log): with --cam-log
    each vehicle is one object, joined with its station, and the conflict log says which stations they were."""
    log = tmp_path / "cam.jsonl"
    _write_cam_log(log, seconds=6.0)
    assert _drs_bag("convert", "--format", "cam", log, "--v2x-origin", ORIGIN, "--out", tmp_path / "bag"
                    ).returncode == 0
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "fused", "--cam-log", log, "--v2x-origin", ORIGIN)
    assert res.returncode == 0, res.stderr
    plain = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "plain")
    assert plain.returncode == 0, plain.stderr
    fused, alone = pd.read_csv(tmp_path / "fused" / "risk.csv"), pd.read_csv(tmp_path / "plain" / "risk.csv")
    assert len(fused) == len(alone) and fused.groupby("t").size().max() == 2          # not four: one per vehicle
    assert (fused.station_id == fused.id).mean() > 0.9 and set(fused.id) == {FOLLOWER, LEADER}
    pd.testing.assert_frame_equal(fused.drop(columns="station_id"), alone)       # joined: the sensor's state
    events = pd.read_csv(tmp_path / "fused" / "conflicts.csv")
    assert len(events) and (events.ego_station_id == FOLLOWER).all() and (events.foe_station_id == LEADER).all()
    # A log of another day does not overlap the bag: refused in one line; --cam-log needs the origin.
    other = tmp_path / "other.jsonl"
    _write_cam_log(other, seconds=2.0, t0=1797600000.0 + 86400)
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "x", "--cam-log", other, "--v2x-origin", ORIGIN)
    assert res.returncode == 1 and "no overlap" in res.stderr and "Traceback" not in res.stderr
    res = _drs_bag("replay", tmp_path / "bag", "--out", tmp_path / "y", "--cam-log", log)
    assert res.returncode == 1 and "--v2x-origin" in res.stderr


def _free_udp_ports(n: int) -> list[int]:
    socks = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(n)]
    for s in socks:
        s.bind(("127.0.0.1", 0))
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


@requires_netns
@pytest.mark.parametrize("seconds", [9.0, 2.5], ids=["conflict clears", "cams stop mid-conflict"])
def test_live_bridge_cams_in_denm_out_equal_to_the_offline_replay(tmp_path, seconds):
    """risk_node and v2x_bridge on loopback: the CAMs of a closing pair in over UDP, DENMs collisionRisk out
    over UDP; the recorded objects replayed offline give the same DENM bytes. Where the CAMs stop while the
    conflict is on, the warning is cancelled stale_timeout (0.5 s) after risk_node's last assessed frame."""
    denms, objects = tmp_path / "denms.txt", tmp_path / "objects"
    cam_port, denm_port = _free_udp_ports(2)       # free here too where no namespace is made (test/netns.py)
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args --params-file config/risk_node.yaml > {tmp_path}/node.log 2>&1 &
NODE=$!
$PY -m drs_ros.ros.v2x_bridge --ros-args -p origin_lat:={SITE.lat} -p origin_lon:={SITE.lon} -p cam_port:={cam_port} \
  -p denm_destination:=127.0.0.1:{denm_port} > {tmp_path}/bridge.log 2>&1 &
BRIDGE=$!
$PY -m drs_ros.cli.bag record --topics /drs/objects /drs/risk --out {objects} \
  --type /drs/objects=sensor_msgs/msg/PointCloud2 --type /drs/risk=sensor_msgs/msg/PointCloud2 \
  --ready-file {objects}.ready &
REC=$!
$PY -m test.v2x_peer listen --port {denm_port} --out {denms} --timeout 90 --sent {denms}.sent &
LISTEN=$!
$PY -m test.ros_client '[{{"matched": ["/drs/objects=2", "/drs/risk", "/drs/conflicts"]}}, \
  {{"diagnostics": {{"input_publishers": 1}}}}]'
while [ ! -f {denms}.ready ] || [ ! -f {objects}.ready ]; do sleep 0.05; done
$PY -m test.v2x_peer send --port {cam_port} --seconds {seconds}
touch {denms}.sent
wait $LISTEN
kill -INT $REC; wait $REC
kill -INT $BRIDGE; wait $BRIDGE || {{ echo "bridge failed"; cat {tmp_path}/bridge.log; exit 3; }}
kill -INT $NODE; wait $NODE
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert '"/drs/objects": [1, 2]' in res.stdout, res.stdout
    live = denms.read_text().split()
    decoded = [codec.decode("DENM", bytes.fromhex(h))["denm"] for h in live]
    assert decoded and decoded[0]["situation"]["eventType"] == {"causeCode": 97, "subCauseCode": 1}
    # One event (one actionID) as a rule; under load a CAM refused as stale can end it and a second begin. Each
    # is cancelled, and the last DENM is a cancellation.
    actions = [(d["management"]["actionID"]["originatingStationID"], d["management"]["actionID"]["sequenceNumber"])
               for d in decoded]
    cancelled = {a for a, d in zip(actions, decoded) if d["management"].get("termination") == "isCancellation"}
    assert cancelled == set(actions) and decoded[-1]["management"]["termination"] == "isCancellation"
    out = tmp_path / "offline"
    rep = _drs_bag("replay", _assessed_objects(objects, tmp_path / "assessed"), "--out", out, "--v2x-origin", ORIGIN)
    assert rep.returncode == 0, rep.stderr
    offline = [json.loads(line)["uper"] for line in (out / "denm.jsonl").read_text().splitlines()]
    assert live == offline
    if seconds < 9:
        last = pd.read_csv(out / "risk.csv").t.max()        # risk_node's last assessed frame
        assert decoded[-1]["management"]["referenceTime"] == units.timestamp_its(last + 0.5)


def _assessed_objects(recorded, out):
    """The recorded ``/drs/objects`` frames that risk_node assessed (those with a ``/drs/risk`` of their stamp), as
    a bag: under load its best-effort input may lose a frame that the (reliable) recorder got, and a frame
    superseded before it was assessed was never assessed; the offline replay of the same frames gives the same
    DENMs. Everything else is copied byte for byte."""
    from drs_ros.bag import read_bag
    from drs_ros.bag.io import write_bag

    def stamp(msg):
        return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec

    with read_bag(recorded) as bag:
        assessed = {stamp(msg) for _, _, msg in bag.messages(["/drs/risk"])}
        objects = [(t, stamp(msg)) for _, t, msg in bag.messages(["/drs/objects"])]
        raw = [(t, data) for _, _, t, data in bag.raw_messages(["/drs/objects"])]
        with write_bag(out, road=bag.road()) as writer:
            writer.add_topic("/drs/objects", "sensor_msgs/msg/PointCloud2")
            for (t, header), (_, data) in zip(objects, raw, strict=True):
                if header in assessed:
                    writer.write_raw("/drs/objects", t, data)
    assert assessed and len(assessed) >= 0.8 * len(objects), (len(assessed), len(objects))
    return out


def test_a_warning_without_a_known_position_says_unavailable():
    service = DenmService(SITE, DenmSettings(1))
    ev = _conflict(3)
    ev.ego_x = ev.ego_y = float("nan")
    new, = service.update(1797600000.0, [ev], [], {})
    pos = codec.decode("DENM", new.uper)["denm"]["management"]["eventPosition"]
    assert (pos["latitude"], pos["longitude"]) == (900000001, 1800000001)


@requires_netns
def test_the_bridge_refuses_a_missing_origin_an_unknown_parameter_and_a_taken_port_in_one_line(tmp_path):
    free, taken = _free_udp_ports(2)
    res = run_in_netns(f"""
$PY -m drs_ros.ros.v2x_bridge --ros-args -p cam_port:={free} || echo "rc=$?"
$PY -m drs_ros.ros.v2x_bridge --ros-args -p origin_lat:=48.0 -p origin_lon:=11.0 -p cam_prot:=1 || echo "rc=$?"
$PY -c "import socket, time; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(('127.0.0.1', {taken})); \
open('{tmp_path}/bound', 'w').close(); time.sleep(60)" &
while [ ! -f {tmp_path}/bound ]; do sleep 0.05; done
$PY -m drs_ros.ros.v2x_bridge --ros-args -p origin_lat:=48.0 -p origin_lon:=11.0 -p cam_port:={taken} || echo "rc=$?"
""", timeout=120, logs=tmp_path)
    lines = [line for line in res.stderr.splitlines() if line.startswith("v2x_bridge: error:")]
    assert res.stdout.count("rc=1") == 3, res.stdout + res.stderr
    assert "origin_lat and origin_lon" in lines[0] and "cam_prot" in lines[1] and "in use" in lines[2], lines
    assert "Traceback" not in res.stderr


def _bridge_values(**changes):
    from drs_ros.v2x.bridge import PARAMETERS

    return {**{name: default for name, (default, _) in PARAMETERS.items()}, "origin_lat": SITE.lat,
            "origin_lon": SITE.lon, **changes}


def test_a_live_change_of_the_bridge_takes_effect_or_is_refused_whole():
    from drs_ros.v2x.bridge import DenmBridge

    bridge = DenmBridge(_bridge_values())
    bridge.change({"denm_destination": "10.0.0.7:4000", "denm_min_level": 1, "transmission_interval": 0.5,
                   "cam_timeout": 0.25, "btp_header": True, "max_stations": 3, "frame_id": "site"})
    assert bridge.destination == ("10.0.0.7", 4000) and bridge.frame_id == "site"
    assert (bridge.denms.settings.min_level, bridge.denms.settings.transmission_interval) == (1, 0.5)
    assert (bridge.receiver.timeout_ms, bridge.receiver.btp_header, bridge.receiver.max_stations) == (250, True, 3)
    # A datagram leaves behind the BTP-B header now: 4 bytes more than the DENM.
    new, = bridge.denms.update(1797600000.0, [_conflict(3)], [], {})
    assert len(bridge.datagram(new)) == len(new.uper) + 4
    # One bad value refuses the whole change: the good one beside it is not applied either.
    for bad in ({"relevance_distance": "far"}, {"denm_destination": "nowhere"}, {"cam_timeout": -1.0}):
        with pytest.raises(V2XError):
            bridge.change({"denm_min_level": 2, **bad})
        assert bridge.denms.settings.min_level == 1 and bridge.destination == ("10.0.0.7", 4000)
        assert bridge.receiver.timeout_ms == 250
    with pytest.raises(V2XError, match="origin_lat and origin_lon"):
        DenmBridge(_bridge_values(origin_lat=None))


def test_the_bridge_cancels_at_once_on_a_conflicts_frame_that_only_ends_events():
    """risk_node's conflicts frame when its input went silent has no risk frame of its stamp: it only ends events,
    needs no positions and does not wait for one; a frame with open events does wait for its risk frame."""
    from drs_ros.v2x.bridge import DenmBridge

    bridge = DenmBridge(_bridge_values())
    ns = 1797600000 * 10**9
    ev = _conflict(3)
    bridge.risk(ns, {ev.ego_id: (1.0, 2.0)})
    assert [d.action for d in bridge.conflicts(ns, [ev], [])] == ["new"]
    ended = _closed(_conflict(3))
    ended.end_reason = "input_lost"
    (cancel,) = bridge.conflicts(ns + 5 * 10**8, [], [ended])
    assert cancel.action == "cancel" and cancel.t == pytest.approx(1797600000.5)
    assert bridge.counters["denm_frames_without_risk"] == 0 and bridge.denms.active == 0
    # An open event's frame waits for its risk frame, and goes out once it is there.
    later = _conflict(3, ego=7)
    assert bridge.conflicts(ns + 10**9, [later], []) == []
    assert [d.action for d in bridge.risk(ns + 10**9, {7: (3.0, 4.0)})] == ["new"]


def _set_each(values: dict) -> str:
    """ros_client steps: each parameter set on its own, then all read back."""
    return json.dumps([*({"set": {k: v}} for k, v in values.items()), {"get": list(values)}])


def _check_each(lines: list[str], values: dict, refused: set[str]) -> None:
    """Each set is applied (and read back) or refused with a reason (and the old value kept)."""
    results = [json.loads(line) for line in lines]
    got = results[-1]["get"]
    for out in results[:-1]:
        (name, value), = out["set"].items()
        (result,) = out["results"]
        if name in refused:
            assert not result["ok"] and result["reason"] and got[name] != value, (name, result, got[name])
        else:
            assert result["ok"] and got[name] == value, (name, result, got[name])


# v2x_bridge: a valid new value of every parameter (read-only ones are refused, by rclpy, with its reason) and a
# few that the bridge itself refuses.
BRIDGE_LIVE = {"origin_lat": 48.5, "origin_lon": 11.5, "station_id": 7, "cam_port": 37011, "bind_address": "0.0.0.0",
               "denm_destination": "127.0.0.1:37099", "btp_header": True, "denm_min_level": 2,
               "transmission_interval": 0.5, "relevance_distance": "lessThan50m", "cam_timeout": 2.0, "rate_hz": 5.0,
               "frame_id": "site", "max_stations": 10, "cpm_destination": "127.0.0.1:37098", "cpm_interval": 0.5,
               "cpm_sensor_type": "lidar", "cpm_sensor_range": 80.0, "cpm_max_bytes": 1200, "cpm_objects": True}
BRIDGE_READ_ONLY = {"origin_lat", "origin_lon", "station_id", "cam_port", "bind_address", "rate_hz"}
BRIDGE_BAD = {"relevance_distance": "far", "denm_destination": "nowhere", "denm_min_level": 7, "cam_timeout": -1.0,
              "cpm_sensor_type": "sonar", "cpm_destination": "here", "cpm_interval": 5.0}


def _risk_node_live() -> tuple[dict, set[str]]:
    """A new value of every risk_node parameter of its own type (in range), and the read-only ones."""
    from drs_ros.assessment import PARAMETERS

    values, read_only = {}, set()
    for name, (default, described) in PARAMETERS.items():
        if isinstance(default, bool):
            values[name] = not default
        elif described.lo is not None and described.hi is not None:
            value = described.lo + 0.25 * (described.hi - described.lo)
            values[name] = int(value) if isinstance(default, int) else float(value)
        else:
            values[name] = {"params_file": "config/drs_paper.yaml", "road_file": "bags/sumo_highway/road.yaml",
                            "frame_id": "world"}.get(name, "x")
        if described.read_only:
            read_only.add(name)
    return values, read_only


@requires_netns
def test_every_parameter_of_both_nodes_is_applied_or_refused_live(tmp_path):
    """ros2 param set on each parameter: applied (and read back) or refused with the reason, for risk_node and
    v2x_bridge alike."""
    from drs_ros.v2x.bridge import PARAMETERS

    assert set(BRIDGE_LIVE) == set(PARAMETERS)          # every parameter of the bridge is set
    cam_port, = _free_udp_ports(1)
    node_values, node_read_only = _risk_node_live()
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node > {tmp_path}/node.log 2>&1 &
NODE=$!
$PY -m drs_ros.ros.v2x_bridge --ros-args -p origin_lat:=48 -p origin_lon:={SITE.lon} -p cam_port:={cam_port} \
  > {tmp_path}/bridge.log 2>&1 &
BRIDGE=$!
$PY -m test.ros_client '{_set_each(node_values)}' > {tmp_path}/node.jsonl
$PY -m test.ros_client '{_set_each({"rate_Hz": 5.0})}' > {tmp_path}/typo.jsonl
DRS_CLIENT_NODE=/drs/v2x_bridge $PY -m test.ros_client '{_set_each(BRIDGE_LIVE)}' > {tmp_path}/bridge.jsonl
DRS_CLIENT_NODE=/drs/v2x_bridge $PY -m test.ros_client '{_set_each(BRIDGE_BAD)}' > {tmp_path}/bad.jsonl
kill -INT $BRIDGE; wait $BRIDGE
kill -INT $NODE; wait $NODE
""", timeout=240, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr + (tmp_path / "bridge.log").read_text()
    lines = {name: (tmp_path / f"{name}.jsonl").read_text().splitlines() for name in ("node", "bridge", "bad")}
    assert len(lines["node"]) == len(node_values) + 1, lines["node"] + [(tmp_path / "node.log").read_text()]
    # risk_node: a value that its settings refuse (a level against the parameter file's others) is refused too,
    # with the reason; every result is one or the other, as read back.
    node_results = [json.loads(line) for line in lines["node"][:-1]]
    node_refused = node_read_only | {next(iter(out["set"])) for out in node_results if not out["results"][0]["ok"]}
    assert node_read_only <= node_refused and len(node_refused) < len(node_values) // 2, node_refused
    _check_each(lines["node"], node_values, node_refused)
    _check_each(lines["bridge"], BRIDGE_LIVE, BRIDGE_READ_ONLY)
    _check_each(lines["bad"], BRIDGE_BAD, set(BRIDGE_BAD))
    reasons = [json.loads(line)["results"][0]["reason"] for line in lines["bad"][:-1]]
    assert "far" in reasons[0] and "nowhere" in reasons[1], reasons
    assert "sonar" in reasons[4] and "cpm_destination must be host:port" in reasons[5], reasons
    # A name the node does not have is refused by name (rclpy's own refusal says "undeclared parameter(s): []").
    typo = (tmp_path / "typo.jsonl").read_text().splitlines()
    _check_each(typo, {"rate_Hz": 5.0}, {"rate_Hz"})
    assert "unknown parameter(s) rate_Hz; risk_node has input_format" in json.loads(typo[0])["results"][0]["reason"]


def test_a_cam_generated_further_from_its_reception_than_cam_timeout_is_refused_and_counted():
    receiver = CamReceiver(SITE, cam_timeout=1.0)
    now = units.timestamp_its(1797600000.0)
    follower, _ = closing_pair(0.0, now - 300)          # generated 0.3 s before reception: taken
    assert receiver.receive(encode_cam(follower, SITE), now) == "accepted"
    _, late = closing_pair(0.0, now - 2500)                   # 2.5 s before: not this moment's state
    assert receiver.receive(encode_cam(late, SITE), now) == "generation_time_off"
    assert receiver.counts["generation_time_off"] == 1 and receiver.stations == 1


def test_a_cam_log_whose_times_are_not_reception_times_says_so_in_one_line(tmp_path):
    # The same CAMs (generated at Unix times), logged with times that run from 0 s: every CAM is generated
    # further from its logged reception than cam_timeout. Before, 80 were accepted and the cars placed 200-500 m
    # from where they were (their states moved on over the 26.6 s the 16-bit generation time was off).
    good, shifted = tmp_path / "cam.jsonl", tmp_path / "from_zero.jsonl"
    _write_cam_log(good, seconds=4.0)
    rows = [json.loads(line) for line in good.read_text().splitlines()]
    shifted.write_text("".join(json.dumps({"t": round(r["t"] - 1797600000.0, 3), "uper": r["uper"]}) + "\n"
                               for r in rows))
    res = _drs_bag("convert", "--format", "cam", shifted, "--v2x-origin", ORIGIN, "--out", tmp_path / "bag")
    errors = [line for line in res.stderr.splitlines() if "error:" in line]
    assert res.returncode == 1 and len(errors) == 1 and "Traceback" not in res.stderr, res.stderr
    assert "before 2004" in errors[0] and "80 of its 80 CAMs" in errors[0] and "reception time" in errors[0]
    assert not (tmp_path / "bag").exists()
