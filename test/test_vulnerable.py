"""Pedestrians and cyclists as road users of their own (issue 36): classes from every input, the model by class
(drs_ros.model.vulnerable), the conflict log, the INTERACTION people files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from drs_ros.conflicts import ConflictSettings, ConflictTracker
from drs_ros.data.classes import class_codes
from drs_ros.data.errors import DataError
from drs_ros.data.readers import load_recording
from drs_ros.model import VehicleFrame, assess
from drs_ros.model.frame import CLASS_BICYCLE, CLASS_CAR, CLASS_PEDESTRIAN, CLASS_TRUCK, CLASS_UNKNOWN
from drs_ros.model.parameters import Guards
from drs_ros.model.vulnerable import implausible_pedestrians, path_entries, walking
from test.helpers import default_drs_parameters

CAR, PED, BIKE = CLASS_CAR, CLASS_PEDESTRIAN, CLASS_BICYCLE


def _frame(rows: list[tuple]) -> VehicleFrame:
    """Rows (id, x, y, yaw, v, cls) with the sizes of their classes."""
    ids, x, y, yaw, v, cls = (np.array(c) for c in zip(*rows, strict=True))
    length = np.where(cls == PED, 0.5, np.where(cls == BIKE, 1.8, 4.5))
    width = np.where(cls == PED, 0.5, np.where(cls == BIKE, 0.6, 1.8))
    return VehicleFrame.from_arrays(id=ids, x=x, y=y, yaw=yaw, v=v, a=np.zeros(len(ids)), length=length,
                                    width=width, cls_=cls)


def test_class_names_of_every_dataset_and_unknown_ones_named_once():
    codes, unknown = class_codes(["Car", " pedestrian", "bicycle", "Truck_Bus", "scooter", "scooter", "tram"])
    assert codes.tolist() == [CAR, PED, BIKE, CLASS_TRUCK, CLASS_UNKNOWN, CLASS_UNKNOWN, CLASS_UNKNOWN]
    assert unknown == ("scooter", "tram")


def test_a_pedestrian_gets_no_advice_no_leader_and_is_no_leader():
    # A car 20 m behind a pedestrian walking along its lane, a second car 40 m ahead of the first.
    frame = _frame([(1, 0.0, 0.0, 0.0, 10.0, CAR), (2, 20.0, 0.0, 0.0, 1.4, PED), (3, 40.0, 0.0, 0.0, 10.0, CAR)])
    risk = assess(frame, default_drs_parameters())
    assert math.isnan(risk.accel[1]) and math.isnan(risk.field[1]) and math.isnan(risk.danger_probability[1])
    assert risk.leader_id.tolist() == [3, -1, -1]         # the pedestrian is nobody's leader, and has none
    assert risk.cls.tolist() == [CAR, PED, CAR]


def test_a_pedestrian_stepping_into_the_path_is_a_standing_leader_there():
    g = Guards()
    # The pedestrian 30 m ahead, 4 m to the left, walking toward the path at 1.4 m/s: the corridor edge is at
    # 0.9 + 0.25 m, D = 2.85 m, t_enter = (-1.4 + sqrt(1.96 + 2 * 0.5 * 2.85)) / 0.5 = 2.164 s; the car's rear passes
    # at (30 + 2.25 + 0.25) / 12 = 2.71 s: it may be in the path; the gap is 30 - 2.25 - 0.25 = 27.5 m.
    frame = _frame([(1, 0.0, 0.0, 0.0, 12.0, CAR), (2, 30.0, 4.0, -math.pi / 2, 1.4, PED)])
    entries = path_entries(frame, walking(frame, g), g)
    assert entries.vehicle.tolist() == [0] and entries.person.tolist() == [1]
    np.testing.assert_allclose(entries.gap, [27.5])
    np.testing.assert_allclose(entries.t_front, [27.5 / 12.0])
    # Walking away from the road, or 8 m out and standing (t_enter = sqrt(2 * 6.85 / 0.5) = 5.2 s > 4 s): not.
    for yaw, y, v in ((math.pi / 2, 4.0, 1.4), (0.0, 8.0, 0.0)):
        away = frame.with_values(yaw=np.array([0.0, yaw]), y=np.array([0.0, y]), v=np.array([12.0, v]))
        assert not path_entries(away, walking(away, g), g).vehicle.size
    pfile = default_drs_parameters()
    risk = assess(frame, pfile)
    alone = assess(frame.take(np.array([0])), pfile)
    assert risk.accel[0] < alone.accel[0] - 0.5            # it yields
    # The pedestrian's level: the deceleration the car needs to stop short of it, 144 / 55 = 2.62 m/s^2.
    np.testing.assert_allclose(risk.drac[1], 144.0 / 55.0)
    np.testing.assert_allclose(risk.ttc[1], 27.5 / 12.0)
    caution, warning, _ = pfile.guards.level_thresholds
    assert risk.level[1] == (2 if -risk.drac[1] <= warning else 1 if -risk.drac[1] <= caution else 0)


def test_pedestrians_give_each_other_no_level_and_a_fast_pedestrian_is_a_vehicle():
    frame = _frame([(1, 0.0, 0.0, 0.0, 1.4, PED), (2, 0.6, 0.0, math.pi, 1.4, PED)])
    risk = assess(frame, default_drs_parameters())
    assert risk.level.tolist() == [0, 0] and np.isinf(risk.ttc).all()
    fast = frame.with_values(v=np.array([15.0, 1.4]))
    assert implausible_pedestrians(fast, Guards()) == 1
    assert np.isfinite(assess(fast, default_drs_parameters()).accel[0])


def test_a_car_behind_a_pedestrian_standing_in_its_lane_stops_short_of_it():
    # Physical property: following the advice (ballistic update, 0.1 s), from 50 km/h, no collision.
    pfile = default_drs_parameters()
    x, v, dt = 0.0, 13.89, 0.1
    ped_x = 80.0
    for _ in range(400):
        frame = _frame([(1, x, 0.0, 0.0, v, CAR), (2, ped_x, 0.3, 0.0, 0.0, PED)])
        a = float(assess(frame, pfile).accel[0])
        v_next = max(0.0, v + a * dt)
        x += 0.5 * (v + v_next) * dt
        v = v_next
    assert v < 0.1 and ped_x - 0.25 - (x + 2.25) > 0.5, (x, v)


def _tracker_events(frames: list[VehicleFrame], settings: ConflictSettings | None = None) -> list:
    tracker = ConflictTracker(settings)
    events = []
    for k, frame in enumerate(frames):
        events.extend(tracker.update(0.1 * k, frame, assess(frame, default_drs_parameters())).closed)
    return events + list(tracker.finish())


def test_the_conflict_log_types_pedestrian_events_and_leaves_out_pedestrian_pairs():
    # A car at 10 m/s toward a pedestrian crossing its path 20 m ahead, and two pedestrians walking into each other.
    frames = [_frame([(1, 10.0 * 0.1 * k, 0.0, 0.0, 10.0, CAR), (2, 20.0, -3.0 + 1.4 * 0.1 * k, math.pi / 2, 1.4, PED),
                      (3, 60.0 + 0.14 * k, 30.0, 0.0, 1.4, PED), (4, 64.0 - 0.14 * k, 30.0, math.pi, 1.4, PED)])
              for k in range(30)]
    events = _tracker_events(frames)
    assert events and all({ev.ego_id, ev.foe_id} == {1, 2} for ev in events)
    ev = events[0]
    assert (ev.ego_id, ev.type, ev.ego_class, ev.foe_class) == (1, "pedestrian", "car", "pedestrian")
    logged = _tracker_events(frames, ConflictSettings(pedestrian_pairs=True))
    assert any({e.ego_id, e.foe_id} == {3, 4} for e in logged)


def test_conflict_classes_travel_in_the_message():
    from drs_ros.conflicts import Conflict
    from msg_adapters.conflicts import conflict_to_message, message_to_conflict
    from msg_adapters.types import rosbags_types

    ev = Conflict(7, 9, 1.0, type="cyclist", ego_class="truck", foe_class="bicycle", end_reason="clear")
    back = message_to_conflict(conflict_to_message(ev, rosbags_types()))
    assert (back.type, back.ego_class, back.foe_class) == ("cyclist", "truck", "bicycle")


# --- INTERACTION people files, in the dataset's published layout -----------------------------------------

VEHICLES = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n"
PEOPLE = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n"


def _interaction(tmp_path: Path, people_t0_ms: int = 100, people_x: float = 1010.0) -> Path:
    rows = [f"1,{k},{100 * k},car,{1000 + 0.8 * k:.3f},950.000,8.000,0.000,0.000,4.6,1.9" for k in range(1, 31)]
    (tmp_path / "vehicle_tracks_000.csv").write_text(VEHICLES + "\n".join(rows) + "\n")
    walk = [f"P1,{k},{people_t0_ms + 100 * (k - 1)},pedestrian/bicycle,{people_x:.3f},{940 + 0.13 * k:.3f},0.000,1.300"
            for k in range(1, 31)]
    ride = [f"P2,{k},{people_t0_ms + 100 * (k - 1)},pedestrian/bicycle,{people_x + 0.5 * k:.3f},945.000,5.000,0.000"
            for k in range(1, 31)]
    (tmp_path / "pedestrian_tracks_000.csv").write_text(PEOPLE + "\n".join(walk + ride) + "\n")
    return tmp_path / "vehicle_tracks_000.csv"


def test_an_interaction_recording_reads_with_its_people_in_one_command(tmp_path):
    rec = load_recording("interaction", [_interaction(tmp_path)], None)
    frame = rec.frames[-1]
    by_id = {int(i): k for k, i in enumerate(frame.id)}
    assert set(by_id) == {1, 1_000_001, 1_000_002}
    walker, rider = by_id[1_000_001], by_id[1_000_002]
    assert frame.cls[walker] == PED and frame.cls[rider] == BIKE and frame.cls[by_id[1]] == CAR
    assert (frame.length[walker], frame.width[walker]) == (0.5, 0.5)
    np.testing.assert_allclose(frame.yaw[[walker, rider]], [math.pi / 2, 0.0], atol=1e-9)
    np.testing.assert_allclose(frame.v[[walker, rider]], [1.3, 5.0], atol=1e-9)


def test_interaction_people_files_that_do_not_belong_are_refused(tmp_path):
    vehicles = _interaction(tmp_path)
    with pytest.raises(DataError, match="a pedestrian file; give the vehicle file of its recording first"):
        load_recording("interaction", [tmp_path / "pedestrian_tracks_000.csv"], None)
    later = tmp_path / "other"
    later.mkdir()
    _interaction(later, people_t0_ms=500_000)
    with pytest.raises(DataError, match=r"do not overlap those of vehicle_tracks_000\.csv"):
        load_recording("interaction", [vehicles, later / "pedestrian_tracks_000.csv"], None)
    far = tmp_path / "far"
    far.mkdir()
    _interaction(far, people_x=5000.0)
    with pytest.raises(DataError, match="no person within 100 m"):
        load_recording("interaction", [vehicles, far / "pedestrian_tracks_000.csv"], None)


def test_a_pedestrian_at_vehicle_speed_is_reported_on_diagnostics_and_the_cloud_keeps_classes():
    from drs_ros.assessment import FROM_PARAMETER_FILE, PARAMETERS, Log, RiskAssessment
    from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types
    from msg_adapters.pointcloud import cloud_to_array

    values = {name: (None if default is FROM_PARAMETER_FILE else default) for name, (default, _) in PARAMETERS.items()}
    warnings: list[str] = []
    node = RiskAssessment(values, rosbags_types(), now_ns=0, log=Log(warn=warnings.append))
    scene = _frame([(1, 0.0, 0.0, 0.0, 10.0, CAR), (2, 30.0, 20.0, 0.0, 15.0, PED), (3, 60.0, 5.0, 0.0, 1.2, PED)])
    stamp = 100_000_000
    assert node.take(array_to_cloud(frame_to_objects(scene), stamp, "map", rosbags_types()), stamp)
    points = cloud_to_array(node.assess(stamp).risk)
    by_id = {int(i): k for k, i in enumerate(points["id"])}
    assert points["class"][[by_id[1], by_id[2], by_id[3]]].tolist() == [CAR, PED, PED]
    assert np.isfinite(points["accel"][by_id[2]]) and np.isnan(points["accel"][by_id[3]])
    assert node.diagnostics(stamp)[2]["pedestrian_frames_at_vehicle_speed"] == "1"
    assert any("classed as pedestrians move faster than 7 m/s" in w for w in warnings)


def test_class_names_no_class_knows_are_named_once_in_the_notes(tmp_path):
    vehicles = _interaction(tmp_path)
    text = vehicles.read_text().splitlines()
    text[1:3] = [line.replace(",car,", ",hoverboard,") for line in text[1:3]]
    vehicles.write_text("\n".join(text) + "\n")
    rec = load_recording("interaction", [vehicles], None)
    assert [n for n in rec.notes if "hoverboard" in n] == [
        f"{vehicles}: class name 'hoverboard' not known, read as unknown"]


# --- crossings of the maps --------------------------------------------------------------------------------

def test_the_maps_give_their_pedestrian_crossings_with_their_right_of_way():
    from drs_ros.maps import load_map
    from test.helpers import ROOT

    net = load_map(ROOT / "scenarios" / "intersection_pedestrians" / "net.net.xml").crosswalks
    # netconvert's four crossings of the junction arms, 4 m wide, written with priority (zebra crossings).
    assert len(net) == 4 and net.priority.all() and np.allclose(net.half_width, 2.0)
    np.testing.assert_allclose(np.hypot(net.bx - net.ax, net.by - net.ay), 7.5)
    plain = load_map(ROOT / "scenarios" / "intersection" / "net.net.xml")
    assert not len(plain.crosswalks) and "pedestrian crossings" not in plain.summary()


def test_the_lanelet2_example_map_has_its_crosswalks():
    from drs_ros.maps import load_map
    from test.helpers import SHARED_DATA

    path = SHARED_DATA / "lanelet2_example" / "mapping_example.osm"
    if not path.is_file():
        pytest.skip(f"needs ../shared: {path} is absent")
    walks = load_map(path, origin=(49.0, 8.4)).crosswalks
    assert len(walks) == 8 and walks.priority.all() and (walks.half_width > 0.3).all()


def test_a_pedestrian_waiting_at_a_zebra_crossing_is_expected_to_step_onto_it():
    from drs_ros.model.vulnerable import Crosswalks

    g = Guards()
    # A car at 8 m/s, 14 m from a crossing of its road (axis across it, x = 16); a pedestrian standing at its
    # kerb 1.5 m beyond the corridor edge (y = -2.9: D = 2.9 - 0.9 - 0.25 = 1.75 m). By the reach set it
    # could be there in sqrt(2 * 1.75 / 0.5) = 2.65 s, after the car's rear has passed at (16 + 2.5) / 8 = 2.31 s;
    # waiting at a zebra crossing it steps on at 1.3 m/s: 1.35 s.
    frame = _frame([(1, 0.0, 0.0, 0.0, 8.0, CAR), (2, 16.0, -2.9, 0.0, 0.0, PED)])
    people = walking(frame, g)
    assert not path_entries(frame, people, g).vehicle.size
    zebra = Crosswalks(*(np.array([v]) for v in (16.0, -4.0, 16.0, 4.0, 1.5)), priority=np.array([True]))
    assert path_entries(frame, people, g, crosswalks=zebra).vehicle.tolist() == [0]
    # At a crossing without priority a waiting pedestrian lets the car pass.
    plain = Crosswalks(*(np.array([v]) for v in (16.0, -4.0, 16.0, 4.0, 1.5)), priority=np.array([False]))
    assert not path_entries(frame, people, g, crosswalks=plain).vehicle.size
    assert assess(frame, default_drs_parameters(), crosswalks=zebra).accel[0] < \
        assess(frame, default_drs_parameters()).accel[0]


def test_every_input_keeps_the_classes_of_pedestrians_and_cyclists():
    from drs_ros.v2x.cam import STATION_CLASS
    from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types
    from msg_adapters.autoware import BICYCLE, PEDESTRIAN, TO_MODEL_CLASS
    from msg_adapters.derived_objects import CLASSIFICATION_BIKE, CLASSIFICATION_PEDESTRIAN
    from msg_adapters.derived_objects import TO_MODEL_CLASS as DERIVED
    from msg_adapters.objects import cloud_to_frame

    # The published label numbers: Autoware's ObjectClassification, derived_object_msgs' Object, ETSI StationType.
    assert (BICYCLE, PEDESTRIAN, CLASSIFICATION_PEDESTRIAN, CLASSIFICATION_BIKE) == (6, 7, 4, 5)
    assert (TO_MODEL_CLASS[PEDESTRIAN], TO_MODEL_CLASS[BICYCLE]) == (PED, BIKE)
    assert (DERIVED[CLASSIFICATION_PEDESTRIAN], DERIVED[CLASSIFICATION_BIKE]) == (PED, BIKE)
    assert (STATION_CLASS[1], STATION_CLASS[2]) == (PED, BIKE)
    scene = _frame([(1, 0.0, 0.0, 0.0, 10.0, CAR), (2, 30.0, 20.0, 0.0, 1.0, PED), (3, 60.0, 5.0, 0.0, 5.0, BIKE)])
    points = frame_to_objects(scene)
    points["class"][0] = 42                                       # no class has it: unknown
    decoded = cloud_to_frame(array_to_cloud(points, 0, "map", rosbags_types())).frame
    assert decoded.cls.tolist() == [CLASS_UNKNOWN, PED, BIKE]


def test_with_a_lane_map_a_pedestrians_pet_counts_where_the_footprints_cross():
    """The map knows no pedestrian's path: a car on its lane passing 1 s ahead of a pedestrian crossing it is a
    PET event with the map as without it."""
    from drs_ros.maps import load_map
    from drs_ros.maps.frame import MapTracker
    from test.helpers import ROOT

    lane_map = load_map(ROOT / "scenarios" / "intersection_pedestrians" / "net.net.xml")
    pets = []
    for with_map in (False, True):
        tracker = ConflictTracker(lane_map=lane_map if with_map else None)
        matcher = MapTracker(lane_map)
        events = []
        for k in range(60):
            t = 0.1 * k
            # The car at 10 m/s on WC_1 (y = -1.88) passes x = -40 at t = 2.5 s; the pedestrian walks north across
            # the lane at x = -40 at 1.4 m/s and reaches the car's path about 1 s later.
            scene = _frame([(1, -65.0 + 10.0 * t, -1.88, 0.0, 10.0, CAR),
                            (2, -40.0, -8.0 + 1.4 * t, math.pi / 2, 1.4, PED)])
            on_map = matcher.update(scene.id, scene.x, scene.y, scene.yaw, scene.v, scene.width) if with_map else None
            events += tracker.update(t, scene, assess(scene, default_drs_parameters()), on_map).closed
        events += tracker.finish()
        pets.append([ev.pet for ev in events if ev.type == "pedestrian" and math.isfinite(ev.pet)])
    assert pets[0] and pets[1] == pets[0] and 0.0 < pets[0][0] <= 2.0, pets
