"""Dataset readers: NGSIM, generic CSV, OpenACC, FHWA, NGSIM pair table, pair sources."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drs_ros.data import DataError
from drs_ros.data.fhwa import read_fhwa_pair
from drs_ros.data.generic import ColumnMapping, read_generic, read_generic_tracks
from drs_ros.data.ngsim import read_ngsim, read_ngsim_pairs, read_ngsim_tracks
from drs_ros.data.openacc import ASSUMED_LENGTH, read_openacc
from drs_ros.data.readers import load_pairs, load_recording
from drs_ros.model.frame import CLASS_BICYCLE, CLASS_CAR, CLASS_TRUCK
from test.helpers import FIXTURES, ROOT, SHARED_DATA

FT = 0.3048


def test_ngsim_feet_to_metres_and_centroids():
    tr = read_ngsim_tracks([FIXTURES / "ngsim_small.csv"])
    k = np.flatnonzero((tr["id"] == 2) & np.isclose(tr["t"], 10.1))[0]
    assert tr["x"][k] == pytest.approx(404.0 * FT - 0.5 * 45.0 * FT)   # front centre minus half a length
    assert tr["y"][k] == pytest.approx(-10.5 * FT)
    assert tr["v"][k] == pytest.approx(40.0 * FT) and tr["a"][k] == pytest.approx(-1.0 * FT)
    assert tr["length"][k] == pytest.approx(45.0 * FT) and tr["width"][k] == pytest.approx(8.5 * FT)
    assert tr["cls"][k] == CLASS_TRUCK and tr["lane"][k] == 1 and tr["yaw"][k] == pytest.approx(0.0)
    rec = read_ngsim([FIXTURES / "ngsim_small.csv"])
    assert len(rec) == 3 and list(rec.frames[0].id) == [1, 2] and rec.frames[0].cls[0] == CLASS_CAR


def test_ngsim_wrong_units_hint(tmp_path):
    with pytest.raises(DataError, match=r"wrong units\? NGSIM trajectories are in feet"):
        read_ngsim_tracks([FIXTURES / "ngsim_small.csv"], units="m")   # a 45 m long truck
    with pytest.raises(DataError, match="units must be ft or m"):
        read_ngsim_tracks([FIXTURES / "ngsim_small.csv"], units="yards")


def test_generic_csv_paper_layout():
    tr = read_generic_tracks([FIXTURES / "paper_layout.csv"])
    k = np.flatnonzero((tr["id"] == 7) & np.isclose(tr["t"], 0.1))[0]
    assert (tr["x"][k], tr["v"][k], tr["a"][k], tr["length"][k], tr["lane"][k]) == pytest.approx(
        (1.0, 10.05, 0.5, 4.6, 2))
    assert tr["yaw"][k] == pytest.approx(0.0)
    k = np.flatnonzero((tr["id"] == 8) & np.isclose(tr["t"], 0.1))[0]
    assert tr["yaw"][k] == pytest.approx(math.pi / 2)     # heading from the motion: it moves along +y
    rec = read_generic([FIXTURES / "paper_layout.csv"])
    assert len(rec) == 3 and rec.n_rows == 6


def test_generic_csv_mapping_units_and_front_reference(tmp_path):
    src = tmp_path / "ft.csv"
    src.write_text("veh,ms,px,py,vel,acc,len,wid,hdg\n1,0,100,0,50,0,15,6,0\n1,100,105,0,50,0,15,6,0\n")
    mapping = tmp_path / "map.yaml"
    mapping.write_text("columns: {id: veh, t: ms, x: px, y: py, v: vel, a: acc, length: len, width: wid, yaw: hdg}\n"
                       "units: {length: ft, time: ms, angle: deg}\nposition: front\n")
    tr = read_generic_tracks([src], ColumnMapping.load(mapping))
    assert tr["t"][1] == pytest.approx(0.1)
    assert tr["x"][0] == pytest.approx(100 * FT - 7.5 * FT) and tr["v"][0] == pytest.approx(50 * FT)
    with pytest.raises(DataError, match=r"units\.length must be one of"):
        ColumnMapping.from_mapping({"units": {"length": "furlong"}})
    with pytest.raises(DataError, match="missing column 'id'"):
        load_recording("csv", [src])


def test_openacc_reconstruction_reproduces_spacings_and_speeds():
    path = SHARED_DATA / "openacc_cc0_platoon" / "platoon.csv"
    if not path.is_file():
        pytest.skip("shared OpenACC data not present")
    import pandas as pd

    raw = pd.read_csv(path)
    rec = read_openacc(path)
    assert len(rec) == len(raw) and set(rec.frames[0].id) == {1, 2, 3, 4, 5}
    for k in (0, 5000, 19000):
        f = rec.frames[k]
        order = np.argsort(f.id)
        x, v = f.x[order], f.v[order]
        gaps = x[:-1] - x[1:] - ASSUMED_LENGTH
        np.testing.assert_allclose(gaps, raw.loc[k, ["IVS1", "IVS2", "IVS3", "IVS4"]].to_numpy(float), atol=1e-9)
        np.testing.assert_allclose(v, raw.loc[k, [f"Speed{i}" for i in range(1, 6)]].to_numpy(float))
    # The head vehicle's displacement is the trapezoidal integral of its speed.
    head = np.array([f.x[f.id == 1][0] for f in rec.frames[:101]])
    s = raw.Speed1.to_numpy()[:101]
    assert head[100] - head[0] == pytest.approx(np.sum(0.5 * (s[1:] + s[:-1]) * 0.1))


def test_fhwa_pair_spacing_is_reproduced():
    path = SHARED_DATA / "fhwa_stol_pairs" / "HV" / "run-1-veh-68-pair-32.csv"
    if not path.is_file():
        pytest.skip("shared FHWA data not present")
    import pandas as pd

    raw = pd.read_csv(path)
    pair = read_fhwa_pair(path)
    np.testing.assert_allclose(pair.gap, raw.spacing.to_numpy(), atol=1e-9)
    assert pair.name == "HV/run-1-veh-68-pair-32" and pair.t[0] == 0.0 and pair.dt == pytest.approx(0.1)


def test_ngsim_pair_table():
    path = SHARED_DATA / "ngsim_i80" / "i80_pairs.parquet"
    if not path.is_file():
        pytest.skip("NGSIM pair table not present (it may not be committed)")
    pairs = read_ngsim_pairs(path)
    assert len(pairs) == 142
    p = next(p for p in pairs if p.name == "ngsim/47-39")
    assert p.follower_x[0] == pytest.approx(22.16 - 4.54 / 2)
    assert p.leader_x[0] == pytest.approx(37.21 - 4.82 / 2)
    assert (p.follower_length, p.leader_width) == (4.54, 1.95)


def test_load_pairs_dispatches_by_content(tmp_path):
    pairs = load_pairs([FIXTURES / "pairs"])
    assert sorted(p.name for p in pairs) == sorted(f.stem for f in (FIXTURES / "pairs").glob("*.csv"))
    with pytest.raises(DataError, match="no such file or folder"):
        load_pairs([tmp_path / "nothing"])
    (tmp_path / "empty").mkdir()
    with pytest.raises(DataError, match="no pair CSV files"):
        load_pairs([tmp_path / "empty"])


# --- NGSIM as users have it: any header case, the headerless releases, several recordings in one file ------

_NGSIM_ROWS = (FIXTURES / "ngsim_small.csv").read_text().splitlines()[1:]


def _ngsim_equal(a, b):
    for name in ("t", "id", "x", "y", "v", "a", "length", "width", "cls", "lane"):
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_ngsim_headers_match_regardless_of_case(tmp_path):
    header = (FIXTURES / "ngsim_small.csv").read_text().splitlines()[0]
    exports = {"documented": header.replace("v_length", "v_Length"), "lower": header.lower()}
    reference = read_ngsim_tracks([FIXTURES / "ngsim_small.csv"])
    for name, line in exports.items():
        path = tmp_path / f"{name}.csv"
        path.write_text("\n".join([line, *_NGSIM_ROWS]) + "\n")
        _ngsim_equal(read_ngsim_tracks([path]), reference)


@pytest.mark.parametrize("fields", [18, 24], ids=["I-80/US-101", "Lankershim/Peachtree"])
def test_ngsim_original_headerless_releases(tmp_path, fields):
    # The text releases: no header, blank-separated; the arterial ones carry six zone/movement fields more.
    rows = []
    for line in _NGSIM_ROWS:
        cells = line.split(",")
        rows.append("  ".join(cells[:14] + ["101", "102", "3", "4", "2", "1"][: fields - 18] + cells[14:]))
    path = tmp_path / "trajectories.txt"
    path.write_text("\n".join(rows) + "\n")
    _ngsim_equal(read_ngsim_tracks([path]), read_ngsim_tracks([FIXTURES / "ngsim_small.csv"]))
    path.write_text("\n".join(r + " 0" for r in rows) + "\n")
    with pytest.raises(DataError, match=rf"no header line and {fields + 1} fields per line; the original NGSIM "
                                        r"releases have 18 or 24"):
        read_ngsim_tracks([path])


def _two_locations(path, duplicate=False):
    """i-80 in two recording periods 45 min apart (vehicle 70 in both; frames restart), and us-101."""
    header = ("Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,v_Length,v_Width,"
              "v_Class,v_Vel,v_Acc,Lane_ID,Preceding,Following,Space_Headway,Time_Headway,Location")
    rows = []
    for location, epoch_ms, vehicle in (("i-80", 1113433000000, 70), ("i-80", 1113435700000, 70),
                                        ("us-101", 1118846000000, 5)):
        for frame in (397, 398, 399):
            rows.append(f"{vehicle},{frame},3,{epoch_ms + 100 * frame},10.0,{500 + 5 * frame},0,0,15.0,6.0,2,50.0,"
                        f"0.0,1,0,0,0,0,{location}")
    if duplicate:
        rows.append(rows[0])
    path.write_text("\n".join([header, *rows]) + "\n")
    return path


def test_ngsim_file_with_several_locations_and_periods(tmp_path):
    path = _two_locations(tmp_path / "all.csv")
    with pytest.raises(DataError, match=r"holds 2 locations \(i-80, us-101\); choose one with --location"):
        read_ngsim_tracks([path])
    with pytest.raises(DataError, match="no rows at location 'peachtree'"):
        read_ngsim_tracks([path], location="peachtree")
    tracks = read_ngsim_tracks([path], location="I-80")
    # Vehicle 70 of the second period (45 min later) is another vehicle: 100070, its frames 10 s after the
    # first period's last one (laid end to end, not 2,700 s apart).
    assert sorted(set(tracks["id"].tolist())) == [70, 100070]
    first, second = tracks["t"][tracks["id"] == 70], tracks["t"][tracks["id"] == 100070]
    np.testing.assert_allclose(first, [39.7, 39.8, 39.9])
    np.testing.assert_allclose(second, [49.9, 50.0, 50.1])
    assert len(read_ngsim_tracks([path], location="us-101")["t"]) == 3


def test_ngsim_ids_that_still_collide_name_the_fix(tmp_path):
    path = _two_locations(tmp_path / "dup.csv", duplicate=True)
    with pytest.raises(DataError, match=r"vehicle 70 appears twice at t = 39.7 s: two recordings in one time "
                                        r"base\? Give --location"):
        read_ngsim_tracks([path], location="i-80")
    with pytest.raises(DataError, match="--location applies to --format ngsim only"):
        load_recording("csv", [path], location="i-80")


# --- generic CSV as users have it: no speed column, other time units, class names, INTERACTION ----------

INTERACTION = FIXTURES / "interaction_tracks.csv"
INTERACTION_MAPPING = ROOT / "config" / "mappings" / "interaction.yaml"


def test_interaction_mapping_reads_the_levelx_layout():
    # Speeds from vx/vy, headings from psi_rad, times in ms, class names; the acceleration is estimated, so
    # each track's warm-up (its first 10 samples) is dropped.
    rec = load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING)
    assert rec.estimated == ("a",)
    np.testing.assert_allclose(rec.times, np.round(np.arange(11, 21) * 0.1, 9))
    frame = rec.frames[0]
    np.testing.assert_array_equal(frame.id, [1, 2, 3])
    np.testing.assert_allclose(frame.v, [8.0, 6.0, 4.0], atol=1e-9)
    np.testing.assert_allclose(frame.yaw, [0.0, 0.0, math.pi / 2], atol=1e-6)
    np.testing.assert_allclose(np.concatenate([f.a for f in rec.frames]), 0.0, atol=1e-6)   # constant speeds
    assert list(frame.cls) == [CLASS_CAR, CLASS_CAR, CLASS_BICYCLE]


def test_positions_only_are_estimated_with_the_nodes_estimator(tmp_path):
    from msg_adapters.estimation import WARM_UP, TrackEstimator

    src = tmp_path / "positions.csv"
    import pandas as pd

    pd.read_csv(INTERACTION).drop(columns=["vx", "vy", "psi_rad", "agent_type"]).to_csv(src, index=False)
    mapping = tmp_path / "m.yaml"
    mapping.write_text("columns: {id: track_id, t: timestamp_ms, v: null, a: null, lane: null}\n"
                       "units: {time: ms}\n")
    rec = load_recording("csv", [src], None, mapping)
    assert rec.estimated == ("v", "a")
    # The node's estimator over the same positions, frame by frame: the same numbers once warm.
    full = load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING)
    est = TrackEstimator(timeout=10.0)
    raw = pd.read_csv(INTERACTION)
    expected = {}
    for k, (t, rows) in enumerate(raw.groupby("timestamp_ms")):
        frame = full.frames[0].take(np.arange(3)).with_values(x=rows.x.to_numpy(), y=rows.y.to_numpy())
        out = est.update(t / 1000.0, frame, False, False, True)
        if k >= WARM_UP:
            expected[round(t / 1000.0, 9)] = (out.v.copy(), out.a.copy())
    assert sorted(expected) == list(rec.times)
    for t, frame in rec:
        np.testing.assert_allclose(frame.v, expected[t][0], rtol=1e-12)
        np.testing.assert_allclose(frame.a, expected[t][1], rtol=1e-12, atol=1e-12)
    assert abs(rec.frames[-1].v[0] - 8.0) < 0.05     # and close to the truth by then


def test_time_units_and_frame_index(tmp_path):
    # The same file read with its time as frame numbers x 0.1 s gives the times of the ms reading.
    by_ms = load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING)
    by_frame = load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING, {"t": "frame_id"},
                              time_unit="frame", dt=0.1)
    np.testing.assert_allclose(by_frame.times, by_ms.times)
    with pytest.raises(DataError, match=r"units\.time frame needs dt"):
        load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING, {"t": "frame_id"}, time_unit="frame")
    with pytest.raises(DataError, match="--time-unit and --dt apply to --format csv only"):
        load_recording("ngsim", [FIXTURES / "ngsim_small.csv"], time_unit="ms")


def test_a_time_unit_error_is_refused_with_a_hint(tmp_path):
    # timestamp_ms read as seconds: steps of 100 "s" (today a 3,006,001-frame bag of 500 MB).
    with pytest.raises(DataError, match=r"median time step is 100 s, outside \[0.001, 5\] s: likely milliseconds "
                                        r"read as seconds"):
        load_recording("csv", [INTERACTION], None, INTERACTION_MAPPING, time_unit="s")
    # Positions in feet... read as metres would be fine; in mm read as m: the positions imply 8,000 m/s.
    mm = tmp_path / "mm.csv"
    import pandas as pd

    table = pd.read_csv(INTERACTION)
    table[["x", "y"]] *= 1000.0
    table.drop(columns=["vx", "vy"]).to_csv(mm, index=False)
    with pytest.raises(DataError, match=r"positions imply a median speed of .* m/s, over 90: a length or time unit"):
        load_recording("csv", [mm], None, INTERACTION_MAPPING, {"vx": "", "vy": ""})


def test_a_pair_file_with_time_in_ms_is_refused(tmp_path):
    from drs_ros.data import read_pair_csv, write_pair_csv

    pair = load_pairs([FIXTURES / "pairs"])[0]
    from dataclasses import replace

    write_pair_csv(replace(pair, t=pair.t * 1000.0), tmp_path / "ms.csv")
    with pytest.raises(DataError, match=r"median time step is 100 s.*milliseconds read as seconds"):
        read_pair_csv(tmp_path / "ms.csv")
