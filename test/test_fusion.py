"""Fusion of CAM stations with sensor tracks (drs_ros.v2x.fusion): one object per vehicle, stable ids, both
sources kept, no conflict of a vehicle with itself (issue 35's checks)."""

from __future__ import annotations

import numpy as np

from drs_ros.conflicts import ConflictTracker
from drs_ros.model import VehicleFrame
from drs_ros.v2x.fusion import CAM_ID_BASE, NO_SOURCE, CamFusion
from test.helpers import frame, risk_outputs
from test.netns import requires_netns, run_in_netns

LANES, PER_LANE = 4, 25


def _traffic(t: float) -> VehicleFrame:
    """100 cars in four 3.5 m lanes, 30 m apart, at 20-28 m/s (track ids 1..100)."""
    k = np.arange(LANES * PER_LANE)
    lane, slot = k // PER_LANE, k % PER_LANE
    v = 20.0 + 2.0 * lane
    return VehicleFrame.from_arrays(id=k + 1, x=30.0 * slot + v * t, y=3.5 * lane, yaw=np.zeros(k.size), v=v,
                                    a=np.zeros(k.size), length=np.full(k.size, 4.5), width=np.full(k.size, 1.8))


def _cams(sensors: VehicleFrame, rng: np.random.Generator, error_m=(1.0, 2.0), stations=None) -> VehicleFrame:
    """The same vehicles as CAM stations (ids 5000 + track): each 0-300 ms old (moved on at its speed, as the
    receiver does, so the age shows as the speed's error over it) and 1-2 m off in a random direction."""
    n = len(sensors)
    rows = np.arange(n) if stations is None else stations
    age = rng.uniform(0.0, 0.3, rows.size)
    dv = rng.normal(0.0, 0.3, rows.size)              # the CAM's speed a little off: the extrapolation error
    off = rng.uniform(*error_m, rows.size)
    angle = rng.uniform(0, 2 * np.pi, rows.size)
    return VehicleFrame.from_arrays(id=5000 + sensors.id[rows], x=sensors.x[rows] + off * np.cos(angle) + dv * age,
                                    y=sensors.y[rows] + off * np.sin(angle), yaw=sensors.yaw[rows],
                                    v=sensors.v[rows] + dv, a=sensors.a[rows], length=sensors.length[rows],
                                    width=sensors.width[rows])


def test_the_same_vehicles_in_both_streams_are_one_object_each_and_never_their_own_conflict():
    rng = np.random.default_rng(1)
    fusion, tracker = CamFusion(), ConflictTracker()
    sizes, pairs, wrong = [], 0, 0
    for k in range(100):
        t = 0.1 * k
        sensors = _traffic(t)
        fused = fusion.fuse(t, sensors, _cams(sensors, rng))
        sizes.append(len(fused.frame))
        joined = fused.station_id >= 0
        pairs += int(joined.sum())
        wrong += int(np.count_nonzero(fused.station_id[joined] != 5000 + fused.track_id[joined]))
        fused.frame.validate()
        tick = tracker.update(t, fused.frame)
        # A vehicle and its own CAM are one object: no event can be between them.
        for ev in (*tick.open, *tick.closed):
            assert ev.ego_id % CAM_ID_BASE + 5000 != ev.foe_id % CAM_ID_BASE
    # 100 objects in at least 99 % of the frames, and at least 99 % of the joined pairs the right ones.
    assert np.mean(np.array(sizes) == 100) >= 0.99 and wrong <= 0.01 * pairs and pairs >= 0.99 * 100 * 100
    assert not tracker.open_events or all(ev.ego_id < CAM_ID_BASE and ev.foe_id < CAM_ID_BASE
                                          for ev in tracker.open_events)


def test_two_cars_side_by_side_one_metre_apart_are_not_merged():
    rng = np.random.default_rng(2)
    fusion = CamFusion()
    for k in range(50):
        t = 0.1 * k
        # Lateral gap 1 m between the bodies (centres 2.8 m apart), the same speed.
        sensors = VehicleFrame.from_arrays(id=[1, 2], x=[20.0 * t, 20.0 * t], y=[0.0, 2.8], yaw=[0.0, 0.0],
                                           v=[20.0, 20.0], a=[0.0, 0.0], length=[4.5, 4.5], width=[1.8, 1.8])
        fused = fusion.fuse(t, sensors, _cams(sensors, rng, error_m=(0.0, 1.0)))
        assert len(fused.frame) == 2 and fused.station_id.tolist() == [5001, 5002]
        assert fused.frame.id.tolist() == [1, 2]


def test_a_cam_that_stops_hands_its_vehicle_back_to_the_track_under_the_same_id():
    rng = np.random.default_rng(3)
    fusion = CamFusion()
    ids = []
    for k in range(40):
        t = 0.1 * k
        sensors = _traffic(t)
        cams = _cams(sensors, rng) if k < 20 else _cams(sensors, rng, stations=np.zeros(0, np.int64))
        fused = fusion.fuse(t, sensors, cams)
        ids.append(fused.frame.id.copy())
        assert len(fused.frame) == 100
    assert all(np.array_equal(ids[0], other) for other in ids)


def test_cam_only_and_sensor_only_vehicles_are_kept_and_a_station_heard_first_keeps_its_id():
    rng = np.random.default_rng(4)
    fusion = CamFusion()
    sensors = _traffic(0.0)
    # Vehicle 1 is hidden from the sensors: CAM-only; vehicles 51..100 send no CAM: sensor-only.
    hidden = sensors.take(np.arange(1, 100))
    fused = fusion.fuse(0.0, hidden, _cams(sensors, rng, stations=np.arange(50)))
    assert len(fused.frame) == 100
    cam_only = np.flatnonzero(fused.track_id == NO_SOURCE)
    assert fused.station_id[cam_only].tolist() == [5001] and fused.frame.id[cam_only].tolist() == [CAM_ID_BASE + 5001]
    assert np.all(fused.station_id[fused.track_id > 50] == NO_SOURCE)
    # The sensors see vehicle 1 from the next frame: it is joined, and keeps the id it had.
    fused = fusion.fuse(0.1, _traffic(0.1), _cams(_traffic(0.1), rng, stations=np.arange(50)))
    row = np.flatnonzero(fused.track_id == 1)[0]
    assert fused.station_id[row] == 5001 and fused.frame.id[row] == CAM_ID_BASE + 5001 and len(fused.frame) == 100


def test_without_cams_the_sensors_frame_is_the_output():
    sensors = _traffic(1.0)
    fused = CamFusion().fuse(1.0, sensors, _traffic(1.0).take(np.zeros(0, np.int64)))
    for name in ("id", "x", "y", "yaw", "v", "a", "length", "width", "cls", "lane"):
        np.testing.assert_array_equal(getattr(fused.frame, name), getattr(sensors, name))
    assert np.all(fused.station_id == NO_SOURCE) and np.array_equal(fused.sensor_row, np.arange(100))


def test_risk_node_joins_the_stations_of_v2x_bridge_with_its_objects_in_process():
    """fuse_cams: the objects and the stations of cam_objects (0.2 s older, 1.5 m off) give one object per vehicle,
    the station ids in risk, and no conflict of a vehicle with itself."""
    from drs_ros.assessment import FROM_PARAMETER_FILE, PARAMETERS, RiskAssessment
    from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types
    from msg_adapters.conflicts import message_to_conflict
    from msg_adapters.pointcloud import cloud_to_array

    values = {name: (None if default is FROM_PARAMETER_FILE else default) for name, (default, _) in PARAMETERS.items()}
    node = RiskAssessment({**values, "fuse_cams": True}, rosbags_types(), now_ns=0)
    car = {"yaw": 0.0, "a": 0.0, "length": 4.5, "width": 1.8, "v": 10.0}
    types = rosbags_types()
    ms = 1_000_000
    for k in range(12):
        t_ns = (1000 + 100 * k) * ms
        sensors = frame([{**car, "id": 1, "x": 1.0 * k, "y": 0.0}, {**car, "id": 2, "x": 40.0 + 1.0 * k, "y": 0.0},
                         {**car, "id": 3, "x": 80.0 + 1.0 * k, "y": 3.5}])
        # Stations 501, 502 are cars 1 and 2, stamped 0.2 s earlier (moved on at 10 m/s they are 1.5 m off);
        # 900 is a car the sensors do not see.
        stations = frame([{**car, "id": 501, "x": 1.0 * k - 2.0 + 1.5, "y": 0.0},
                          {**car, "id": 502, "x": 40.0 + 1.0 * k - 2.0 - 1.5, "y": 0.0},
                          {**car, "id": 900, "x": -60.0 + 1.0 * k - 2.0, "y": -3.5}])
        node.take_cams(array_to_cloud(frame_to_objects(stations), t_ns - 200 * ms, "map", types))
        assert node.take(array_to_cloud(frame_to_objects(sensors), t_ns, "map", types), t_ns)
        out = node.assess(t_ns)
    points = cloud_to_array(out.risk)
    by_id = {int(i): k for k, i in enumerate(points["id"])}
    assert len(points) == 4 and {1, 2, 3} <= set(by_id)
    assert points["station_id"][by_id[1]] == 501 and points["station_id"][by_id[2]] == 502
    assert np.isnan(points["station_id"][by_id[3]])
    alone = [k for i, k in by_id.items() if i not in (1, 2, 3)]
    assert points["station_id"][alone].tolist() == [900.0]
    events = [message_to_conflict(c) for c in (*out.conflicts.open, *out.conflicts.closed)]
    assert not [ev for ev in events if ev.ego_id == ev.foe_id]
    assert node.diagnostics(t_ns)[2]["cam_objects_taken"] == "12"
    # Stations older than cam_timeout are not joined: the sensors' three, no station ids.
    node.take_cams(array_to_cloud(frame_to_objects(stations), t_ns - 1500 * ms, "map", types))
    t_ns += 100 * ms
    node.take(array_to_cloud(frame_to_objects(sensors.with_values(x=sensors.x + 1.0)), t_ns, "map", types), t_ns)
    late = cloud_to_array(node.assess(t_ns).risk)
    assert len(late) == 3 and np.isnan(late["station_id"]).all()


def _fusion_bag(path) -> int:
    """Cars 1-3 on /drs/objects at 10 Hz for 6 s, stations 501 (car 1), 502 (car 2) and 900 (unseen) on
    /drs/cam_objects, each stamped 0.2 s before the frame it precedes; returns the number of frames."""
    from drs_ros.bag.io import write_bag
    from drs_ros.bag.layout import OBJECTS_TOPIC
    from msg_adapters import array_to_cloud, frame_to_objects, rosbags_types

    types, car, n = rosbags_types(), {"yaw": 0.0, "a": 0.0, "length": 4.5, "width": 1.8, "v": 10.0}, 60
    with write_bag(path) as bag:
        bag.add_topic(OBJECTS_TOPIC)
        bag.add_topic("/drs/cam_objects", "sensor_msgs/msg/PointCloud2")
        for k in range(n):
            t = 1_000_000_000 + 100_000_000 * k
            x = 1.0 * k
            stations = frame([{**car, "id": 501, "x": x - 0.5, "y": 0.0},
                              {**car, "id": 502, "x": 40 + x - 3.5, "y": 0.0},
                              {**car, "id": 900, "x": -60 + x, "y": -3.5}])
            sensors = frame([{**car, "id": 1, "x": x, "y": 0.0}, {**car, "id": 2, "x": 40.0 + x, "y": 0.0},
                             {**car, "id": 3, "x": 80.0 + x, "y": 3.5}])
            bag.write("/drs/cam_objects", t - 50_000_000, array_to_cloud(frame_to_objects(stations), t - 200_000_000,
                                                                        "map", types))
            bag.write(OBJECTS_TOPIC, t, array_to_cloud(frame_to_objects(sensors), t, "map", types))
    return n


@requires_netns
def test_risk_node_takes_both_inputs_live_and_publishes_one_object_per_vehicle(tmp_path):
    """Real processes in a private network namespace: drs_bag play (objects and cam_objects) -> risk_node with
    fuse_cams -> drs_bag record of /drs/risk."""
    bag, out = tmp_path / "bag", tmp_path / "out"
    frames = _fusion_bag(bag)
    res = run_in_netns(f"""
$PY -m drs_ros.ros.node --ros-args -p fuse_cams:=true > {out}.node.log 2>&1 &
NODE=$!
$PY -m drs_ros.cli.bag record --topics /drs/risk --out {out} --ready-file {out}.ready &
REC=$!
while [ ! -f {out}.ready ]; do sleep 0.05; done
$PY -m drs_ros.cli.bag play {bag} --topics /drs/objects /drs/cam_objects --wait-for-subscribers 30 \\
    --wait-for-topics /drs/risk --wait-for-input-of risk_node
$PY -m test.ros_client '[{{"settled": {frames}}}]' > /dev/null
kill -0 $NODE || {{ echo "risk_node died"; cat {out}.node.log; exit 3; }}
kill -INT $REC; wait $REC
kill -INT $NODE; wait $NODE
echo "node_rc=$?"
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0 and "node_rc=0" in res.stdout, res.stdout + res.stderr
    risk, _ = risk_outputs(out, "/drs/risk")
    joined = [rows for rows in risk.values() if "station_id" in rows.dtype.names
              and {int(s) for s in rows["station_id"][np.isfinite(rows["station_id"])]} == {501, 502, 900}]
    # Each assessed frame after the first CAMs: one object per vehicle (3 tracked, one CAM-only), both joined.
    assert len(joined) >= 0.4 * frames, (len(joined), frames)
    for rows in joined:
        by_station = {int(s): int(i) for s, i in zip(rows["station_id"], rows["id"]) if np.isfinite(s)}
        assert len(rows) == 4 and by_station[501] == 1 and by_station[502] == 2


def test_a_cams_stated_confidences_travel_and_widen_its_gates_up_to_their_bounds():
    import math

    from drs_ros.v2x import SiteFrame
    from drs_ros.v2x.cam import VehicleState, encode_cam, state_from_cam
    from drs_ros.v2x.codec import decode

    site = SiteFrame(48.0, 11.0)
    stated = VehicleState(7, 1000, 10.0, 5.0, 0.3, 12.0, 0.0, position_confidence=6.5, speed_confidence=0.4,
                          heading_confidence=3.0)
    back = state_from_cam(decode("CAM", encode_cam(stated, site)), site, 1000)
    assert not isinstance(back, str)
    assert (back.position_confidence, back.speed_confidence, back.heading_confidence) == (6.5, 0.4, 3.0)
    plain = state_from_cam(decode("CAM", encode_cam(VehicleState(7, 1000, 10.0, 5.0, 0.3, 12.0, 0.0), site)), site,
                           1000)
    assert not isinstance(plain, str) and math.isnan(plain.position_confidence)
    # A CAM 6 m from its track: outside the 4 m gate unless it says its position is only 6.5 m sure (95 %); one
    # that says 50 m is held to the 10 m bound, and a CAM 12 m off stays alone.
    track = frame([{"id": 1, "x": 0.0, "y": 0.0, "yaw": 0.0, "v": 12.0, "a": 0.0, "length": 4.5, "width": 1.8}])
    for off, position, joined in ((6.0, math.nan, False), (6.0, 6.5, True), (12.0, 50.0, False), (9.0, 50.0, True)):
        cam = track.with_values(id=np.array([77]), x=track.x + off)
        fused = CamFusion().fuse(0.0, track, cam, np.array([[position, math.nan, math.nan]]))
        assert bool(fused.station_id[0] == 77) == joined, (off, position)


def test_the_assignment_by_groups_is_the_whole_assignment():
    """:func:`_assign` decides the groups of one track and one CAM at once and the rest together: on random
    candidate sets its pairing is the one linear_sum_assignment gives on the whole matrix (each track free to stay
    alone at cost 1)."""
    from scipy.optimize import linear_sum_assignment

    from drs_ros.v2x.fusion import UNPAIRED, _assign

    rng = np.random.default_rng(0)
    for _ in range(500):
        pairs = np.unique(np.c_[rng.integers(0, 30, 40), rng.integers(0, 30, 40)], axis=0)
        ur, ri = np.unique(pairs[:, 0], return_inverse=True)
        uc, ci = np.unique(pairs[:, 1], return_inverse=True)
        cost = rng.uniform(0.0, 1.0, ri.size)
        matrix = np.full((ur.size, uc.size + ur.size), UNPAIRED)
        matrix[ri, ci] = cost
        matrix[np.arange(ur.size), uc.size + np.arange(ur.size)] = 1.0
        a, b = linear_sum_assignment(matrix)
        whole = {(int(i), int(j)) for i, j in zip(a, b, strict=True) if j < uc.size}
        rows, cols = _assign(ri, ci, cost, ur.size, uc.size)
        assert set(zip(rows.tolist(), cols.tolist(), strict=True)) == whole
