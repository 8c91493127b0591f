"""levelX drone datasets (inD, rounD, exiD) in their published layout, built here (their data may not be
committed): read as recordings, and converted with their Lanelet2 map placed in the tracks' frame from the
recording's UTM origin (the Lanelet2 project's example map stands in for a location's map)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from drs_ros.bag.io import read_bag
from drs_ros.cli.bag import main as drs_bag
from drs_ros.cli.common import run
from drs_ros.data.errors import DataError
from drs_ros.data.levelx import read_levelx
from drs_ros.maps import UtmOrigin, load_map, origin_of_utm
from drs_ros.maps.geometry import point_at
from drs_ros.model.frame import CLASS_CAR, CLASS_PEDESTRIAN
from test.helpers import FIXTURES

EXAMPLE = FIXTURES / "maps" / "lanelet2_example" / "mapping_example.osm"
REFERENCE = (49.0, 8.4)            # somewhere in the example map's place
RATE = 25.0


def _utm(lat: float, lon: float) -> tuple[float, float]:
    import lanelet2
    from lanelet2.core import GPSPoint
    from lanelet2.projection import UtmProjector

    p = UtmProjector(lanelet2.io.Origin(lat, lon), False, False).forward(GPSPoint(lat, lon, 0.0))
    return float(p.x), float(p.y)


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A 3 s recording at 25 Hz: three cars along one of the map's lanes at 8 m/s, and a pedestrian (no size, as
    inD gives its pedestrians), in the levelX frame of a UTM origin 40 m east and 25 m south of the reference."""
    east, north = _utm(*REFERENCE)
    origin = UtmOrigin(REFERENCE[0], REFERENCE[1], east + 40.0, north - 25.0)
    lane_map = load_map(EXAMPLE, origin_of_utm(origin))
    lane = next(k for k in range(lane_map.n_lanes) if lane_map.length[k] > 70 and not lane_map.internal[k])
    centre, s = lane_map.centreline(lane)
    rows, meta = [], []
    for track, s0 in enumerate((5.0, 20.0, 35.0)):
        frames = np.arange(int(3 * RATE))
        xy, heading = point_at(centre, s, s0 + 8.0 * frames / RATE)
        deg = np.degrees(heading)
        for f, (x, y), h in zip(frames, xy, deg, strict=True):
            vx, vy = 8.0 * math.cos(math.radians(h)), 8.0 * math.sin(math.radians(h))
            rows.append((0, track, f, f, x, y, h, 1.8, 4.5, vx, vy, 0.0, 0.0, 8.0, 0.0, 0.0, 0.0))
        meta.append((0, track, 0, frames[-1], frames.size, 1.8, 4.5, "car"))
    x0, y0 = centre[0] + np.array([0.0, 6.0])
    for f in range(int(3 * RATE)):
        rows.append((0, 3, f, f, x0 + 1.2 * f / RATE, y0, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0))
    meta.append((0, 3, 0, int(3 * RATE) - 1, int(3 * RATE), 0.0, 0.0, "pedestrian"))
    folder = tmp_path_factory.mktemp("ind")
    pd.DataFrame(rows, columns=["recordingId", "trackId", "frame", "trackLifetime", "xCenter", "yCenter", "heading",
                                "width", "length", "xVelocity", "yVelocity", "xAcceleration", "yAcceleration",
                                "lonVelocity", "latVelocity", "lonAcceleration", "latAcceleration"]).to_csv(
        folder / "07_tracks.csv", index=False)
    pd.DataFrame(meta, columns=["recordingId", "trackId", "initialFrame", "finalFrame", "numFrames", "width",
                                "length", "class"]).to_csv(folder / "07_tracksMeta.csv", index=False)
    pd.DataFrame([(0, 1, RATE, 13.89, "Tuesday", "08:00", 3.0, 4, 3, 1, REFERENCE[0], REFERENCE[1],
                   origin.easting, origin.northing, 0.01)],
                 columns=["recordingId", "locationId", "frameRate", "speedLimit", "weekday", "startTime",
                          "duration", "numTracks", "numVehicles", "numVRUs", "latLocation", "lonLocation",
                          "xUtmOrigin", "yUtmOrigin", "orthoPxToMeter"]).to_csv(folder / "07_recordingMeta.csv",
                                                                                  index=False)
    return folder / "07_tracks.csv", lane_map.ids[lane]


def test_a_levelx_recording_reads_in_its_frame_with_sizes_for_its_pedestrians(recording):
    path, _ = recording
    rec = read_levelx(path, "ind")
    assert rec.utm_origin is not None and rec.utm_origin.easting > 4e5
    assert len(rec) == 30 and np.isclose(rec.times[1] - rec.times[0], 0.1)
    first = rec.frames[0]
    pedestrian = first.id == 3
    assert first.length[pedestrian][0] == 0.5 and first.width[pedestrian][0] == 0.5
    assert first.cls[pedestrian][0] == CLASS_PEDESTRIAN and set(first.cls[~pedestrian]) == {CLASS_CAR}
    np.testing.assert_allclose(first.v[~pedestrian], 8.0)
    assert not rec.notes        # every class name known


def test_convert_places_the_map_in_the_tracks_frame_from_the_utm_origin(recording, tmp_path, capsys):
    path, lane_id = recording
    assert drs_bag(["convert", "--format", "ind", str(path), "--out", str(tmp_path / "bag"), "--map",
                    str(EXAMPLE)]) == 0
    assert "kept the map" in capsys.readouterr().out
    with read_bag(tmp_path / "bag") as bag:
        source = bag.map_source()
        assert source is not None and source.origin is not None
    assert drs_bag(["replay", str(tmp_path / "bag"), "--out", str(tmp_path / "out")]) == 0
    risk = pd.read_csv(tmp_path / "out" / "risk.csv", keep_default_na=False)
    cars = risk[risk.id != 3]
    # Every car-frame on the lane it was placed on (a car near the lane's end may be matched on its successor).
    assert np.mean(cars.lane == lane_id) > 0.9
    # The reference point's own projection (no shift) leaves the tracks 47 m off their lane: refused.
    status = run("drs_bag", lambda argv: drs_bag(["convert", "--format", "ind", str(path), "--out",
                                                  str(tmp_path / "wrong"), "--map", str(EXAMPLE), "--map-origin",
                                                  f"{REFERENCE[0]},{REFERENCE[1]}"]))
    assert status != 0 and "off the map" in capsys.readouterr().err


def test_a_broken_levelx_recording_is_refused_in_one_line(recording, tmp_path):
    path, _ = recording
    (tmp_path / "01_tracks.csv").write_text(path.read_text())
    with pytest.raises(DataError, match=r"01_tracksMeta\.csv: no such file"):
        read_levelx(tmp_path / "01_tracks.csv", "round")
    (tmp_path / "01_tracksMeta.csv").write_text("trackId,class\n0,car\n")
    (tmp_path / "01_recordingMeta.csv").write_text((path.parent / "07_recordingMeta.csv").read_text())
    with pytest.raises(DataError, match="track 1 of the tracks is not in it"):
        read_levelx(tmp_path / "01_tracks.csv", "exid")
