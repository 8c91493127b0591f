"""Files the project never saw, as a new user has them: NGSIM recording periods, mappings that name absent
columns, foreign pair tables, common mistakes (a folder for a file, the wrong --format), a live recording's
two clocks, and the newcomer's set-up."""

from __future__ import annotations

import json
import re
import subprocess

import numpy as np
import pandas as pd
import pytest
import yaml

from drs_ros.bag import write_bag
from drs_ros.bag.layout import OBJECTS_TOPIC
from drs_ros.calibrate import validate_pairs
from drs_ros.cli import assess as assess_cli
from drs_ros.cli import bag as bag_cli
from drs_ros.cli import calibrate as calibrate_cli
from drs_ros.cli import pairs as pairs_cli
from drs_ros.cli import simulate as simulate_cli
from drs_ros.cli.common import run
from drs_ros.data import DataError, write_pair_csv
from drs_ros.data.ngsim import ID_STRIDE, PERIOD_GAP_S
from drs_ros.data.pair_import import FIELDS, PairMapping
from drs_ros.data.readers import PAIRS_SUMMARY, PAIRS_SUMMARY_COLUMNS, load_pairs, load_recording
from drs_ros.model import VehicleFrame, assess
from msg_adapters import rosbags_types
from msg_adapters.writers import frame_to_message
from test.helpers import FIXTURES, ROOT, SHARED_DATA, default_drs_parameters

FT = 0.3048
NGSIM_HEADER = ("Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,v_length,v_Width,"
                "v_Class,v_Vel,v_Acc,Lane_ID,Preceding,Following,Space_Headway,Time_Headway")


def one_error_line(capsys, prog: str, main, argv: list[str]) -> str:
    """The command's only stderr line, after a failure (exit 1), as a user sees it."""
    assert run(prog, main, [str(a) for a in argv]) == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: error: "), lines
    return lines[0]


def convert_error(capsys, *argv) -> str:
    """The one error line of ``drs_bag convert ARGV``."""
    return one_error_line(capsys, "drs_bag", bag_cli.main, ["convert", *argv])


# --- 1. NGSIM recording periods --------------------------------------------------------------------------

def _two_periods(path, clocks_apart_ms: float):
    """Two recording periods of one location, their frame-0 clocks ``clocks_apart_ms`` apart, frames
    150-399 in both and the same vehicle ids (1, 2 in one lane, 2 ahead): read on one clock they meet."""
    rows = []
    for epoch in (1163019100000, 1163019100000 + clocks_apart_ms):
        for frame in range(150, 400):
            for vehicle, ahead_ft in ((1, 0.0), (2, 80.0)):
                y = 100.0 + 9.8 * (frame - 150) / 10.0 + ahead_ft + (40.0 if epoch > 1163019100000 else 0.0)
                rows.append(f"{vehicle},{frame},250,{epoch + 100 * frame:.0f},6.0,{y:.2f},0,0,15,6,2,9.8,0,1,0,0,0,0")
    path.write_text("\n".join([NGSIM_HEADER, *rows]) + "\n")
    return path


@pytest.mark.parametrize("clocks_apart_ms", [7000.0, 3.25 * 3600e3])
def test_ngsim_periods_follow_each_other_and_never_meet(tmp_path, clocks_apart_ms):
    # 7 s apart (as in the Peachtree export that was merged into overlapping time) or 3 h 15 min apart: either
    # way the second period starts PERIOD_GAP_S after the first one's last sample, and no vehicle of one period
    # is a leader of one of the other (before the fix: 589 of 863 leader links crossed periods).
    rec = load_recording("ngsim", [_two_periods(tmp_path / "p.csv", clocks_apart_ms)], rate_hz=None)
    period = [frame.id // ID_STRIDE for frame in rec.frames]
    assert all(np.unique(p).size == 1 for p in period)
    first = rec.times[[p[0] == 0 for p in period]]
    second = rec.times[[p[0] == 1 for p in period]]
    assert first[0] == pytest.approx(15.0) and first[-1] == pytest.approx(39.9)
    assert second[0] == pytest.approx(39.9 + PERIOD_GAP_S) and second.size == first.size
    pfile = default_drs_parameters()
    links = 0
    for frame, p in zip(rec.frames, period, strict=True):
        risk = assess(frame, pfile)
        led = risk.leader_id >= 0
        assert np.all(risk.leader_id[led] // ID_STRIDE == p[0])
        links += int(led.sum())
    assert links == first.size + second.size          # vehicle 1 follows vehicle 2 in every frame of both
    (note,) = rec.notes
    assert "2 recording periods laid end to end" in note and "ids + 100000, 49.9-74.8 s" in note


def test_ngsim_one_period_alone_and_what_convert_says(tmp_path, capsys):
    path = _two_periods(tmp_path / "p.csv", 7000.0)
    rec = load_recording("ngsim", [path], rate_hz=None, period=2)
    assert {int(i) for f in rec.frames for i in f.id} == {1, 2}          # its own ids, at its own frame times
    assert rec.times[0] == pytest.approx(15.0) and rec.times[-1] == pytest.approx(39.9)
    assert rec.frames[0].x[rec.frames[0].id == 1][0] == pytest.approx((140.0 - 7.5) * FT)
    with pytest.raises(DataError, match=r"--period 3: the file holds 2 recording period\(s\) \(1-2\)"):
        load_recording("ngsim", [path], period=3)
    with pytest.raises(DataError, match="--period applies to --format ngsim only"):
        load_recording("csv", [FIXTURES / "paper_layout.csv"], period=1)
    # convert prints where the periods went, the bag keeps it and info shows it.
    assert run("drs_bag", bag_cli.main, ["convert", "--format", "ngsim", str(path), "--out", str(tmp_path / "b")]) == 0
    out = capsys.readouterr().out
    assert re.search(r"2 recording periods laid end to end, 10 s apart \(period 1: frame 0 at 2006-11-08 "
                     r"20:51:40 UTC, ids \+ 0, 15\.0-39\.9 s; 2: .* 49\.9-74\.8 s\); --period N", out), out
    assert run("drs_bag", bag_cli.main, ["info", str(tmp_path / "b")]) == 0
    assert "note:      " + out.splitlines()[-1].removeprefix("drs_bag: ") in capsys.readouterr().out


# --- 2. mapping entries whose column is absent ------------------------------------------------------------

def test_a_mapped_column_the_file_lacks_is_refused_naming_it(tmp_path, capsys):
    no_yaw = tmp_path / "tracks.csv"
    no_yaw.write_text((FIXTURES / "interaction_tracks.csv").read_text().replace("psi_rad", "heading", 1))
    line = convert_error(capsys, "--format", "csv", no_yaw, "--mapping", ROOT / "config/mappings/interaction.yaml",
                         "--out", tmp_path / "b")
    assert "the mapping reads yaw from column 'psi_rad', which the file does not have" in line
    assert "--column yaw=" in line and not (tmp_path / "b").exists()
    line = convert_error(capsys, "--format", "csv", FIXTURES / "paper_layout.csv", "--column", "v=speedd",
                         "--out", tmp_path / "b")
    assert "reads v from column 'speedd'" in line and "(closest: 'speed')" in line
    # The paper's default columns may still be absent (speed and acceleration then estimated), and a field
    # the user drops is not looked for.
    table = pd.read_csv(FIXTURES / "paper_layout.csv").drop(columns=["speed", "acceleration"])
    table.to_csv(tmp_path / "no_speed.csv", index=False)
    assert load_recording("csv", [tmp_path / "no_speed.csv"], None).estimated == ("v", "a")
    assert len(load_recording("csv", [no_yaw], None, ROOT / "config/mappings/interaction.yaml", {"yaw": ""})) > 0


# --- 3. drs_pairs import validates as drs_calibrate does, and writes its summary --------------------------

def _pair_table(path, jump_at: int | None):
    """Two pairs of 120 steps at 10 Hz (followers 20 m behind at 15 m/s); in pair b, the leader's position
    jumps 40 m at step ``jump_at`` and back (a tracking swap)."""
    t = np.arange(120) * 0.1
    parts = []
    for name in ("a", "b"):
        xl = 30.0 + 15.0 * t
        if name == "b" and jump_at is not None:
            xl[jump_at] += 40.0
        parts.append(pd.DataFrame({"run": name, "time": t, "xf": 10.0 + 15.0 * t, "xl": xl, "vf": 15.0, "vl": 15.0}))
    pd.concat(parts).to_csv(path, index=False)
    return path


IMPORT_COLUMNS = ["--column", "pair=run", "--column", "t=time", "--column", "follower_x=xf", "--column", "leader_x=xl",
                  "--column", "follower_v=vf", "--column", "leader_v=vl"]


def test_pair_import_refuses_or_drops_what_evaluate_refuses(tmp_path, capsys):
    table = _pair_table(tmp_path / "t.csv", jump_at=60)
    line = one_error_line(capsys, "drs_pairs", pairs_cli.main,
                          ["import", table, *IMPORT_COLUMNS, "--out", tmp_path / "o"])
    assert "invalid pairs: t/b: positions jump by more than a physical speed or acceleration allows" in line
    assert "--drop-invalid" in line and not (tmp_path / "o").exists()
    out = tmp_path / "pairs"
    assert run("drs_pairs", pairs_cli.main, ["import", str(table), *IMPORT_COLUMNS, "--out", str(out),
                                             "--drop-invalid"]) == 0
    said = capsys.readouterr().out
    assert "3 pairs from 2" in said and "position_jump" in said, said
    # Step 60 out of place: speeds 59 and 60 (400 m/s) and accelerations 58-60 are beyond a physical bound, so
    # b is cut before steps 60, 61 and 62 (validate's rule): b#0 (60 steps) and b#3 (58) are kept, the two
    # one-step pieces dropped.
    summary = pd.read_csv(out / PAIRS_SUMMARY)
    assert list(summary.columns) == list(PAIRS_SUMMARY_COLUMNS)
    assert summary["pair"].tolist() == ["t/a", "t/b#0", "t/b#3"] and summary["steps"].tolist() == [120, 60, 58]
    assert (summary[["follower_id", "leader_id", "lane"]] == -1).all().all()
    assert summary["duration"].tolist() == pytest.approx([11.9, 5.9, 5.7])
    # What the import wrote, drs_calibrate evaluate reads without --drop-invalid and without a complaint.
    good, issues = validate_pairs(load_pairs([out]))
    assert issues == [] and sorted(p.name for p in good) == ["t/a", "t/b#0", "t/b#3"]
    assert run("drs_calibrate", calibrate_cli.main, ["evaluate", "--pairs", str(out), "--params",
                                                     str(ROOT / "config/idm_paper.yaml"), "--out",
                                                     str(tmp_path / "eval")]) == 0
    assert not pd.read_csv(tmp_path / "eval" / "excluded.csv").shape[0]


def test_pair_import_of_a_clean_table_writes_every_pair_and_the_summary(tmp_path, capsys):
    out = tmp_path / "pairs"
    assert run("drs_pairs", pairs_cli.main, ["import", str(_pair_table(tmp_path / "t.csv", None)), *IMPORT_COLUMNS,
                                             "--out", str(out)]) == 0
    assert "issues" not in capsys.readouterr().out
    summary = pd.read_csv(out / PAIRS_SUMMARY)
    assert summary["pair"].tolist() == ["t/a", "t/b"] and summary["t_start"].tolist() == [0.0, 0.0]
    assert [p.name for p in load_pairs([out])] == ["t/a", "t/b"]


def test_the_documented_pair_mapping_is_the_one_the_code_reads():
    # The example of docs/data.md parses as a pair mapping, with every field the code knows (the three sizes
    # it names in a comment: "likewise leader_length, follower_width, leader_width").
    text = (ROOT / "docs" / "data.md").read_text()
    block = text.split("## Pair tables of other layouts")[1].split("```yaml\n")[1].split("```")[0]
    mapping = PairMapping.from_mapping(yaml.safe_load(block), "docs/data.md")
    in_comment = {"leader_length", "follower_width", "leader_width"}
    assert set(mapping.columns) == set(FIELDS) - in_comment and all(f in block for f in in_comment)
    assert (mapping.reference, mapping.spacing, mapping.default_length) == ("centroid", "gap", 4.5)


# --- 4. common mistakes get messages that say what to do --------------------------------------------------

def test_a_folder_given_for_a_file_says_so(tmp_path, capsys):
    folder = tmp_path / "data"
    folder.mkdir()
    (folder / "a.csv").write_text("x\n")
    for prog, main, argv in (
            ("drs_bag", bag_cli.main, ["convert", "--format", "csv", folder, "--out", tmp_path / "b"]),
            ("drs_simulate", simulate_cli.main, [folder, "--model", "idm", "--params", ROOT / "config/idm_paper.yaml"]),
            ("drs_assess", assess_cli.main, [folder]),
            ("drs_assess", assess_cli.main, [FIXTURES / "scene_small.csv", "--params", folder])):
        line = one_error_line(capsys, prog, main, argv)
        assert f"{folder}: is a folder, not a " in line, line
    assert "(it holds a.csv)" in convert_error(capsys, "--format", "csv", folder, "--out", tmp_path / "b")
    line = convert_error(capsys, "--format", "highd", FIXTURES / "highd_two_directions", "--out", tmp_path / "b")
    assert "is a folder; give a recording's NN_tracks.csv (it holds 01_tracks.csv)" in line


@pytest.mark.parametrize(("fmt", "source", "hint"), [
    ("ngsim", FIXTURES / "interaction_tracks.csv", "the header looks like INTERACTION track files: "
                                                   "try --format interaction"),
    ("csv", FIXTURES / "interaction_tracks.csv", "try --format interaction"),
    ("csv", FIXTURES / "ngsim_small.csv", "the header looks like NGSIM trajectories: try --format ngsim"),
    ("ngsim", FIXTURES / "highd_two_directions" / "01_tracks.csv", "looks like highD/levelX tracks: try --format "
                                                                   "highd"),
    ("highd", FIXTURES / "paper_layout.csv", "looks like the paper's generic layout: try --format csv"),
    ("csv", SHARED_DATA / "openacc_cc0_platoon" / "platoon.csv", "looks like an OpenACC platoon: try --format openacc"),
    ("csv", FIXTURES / "scene_small.csv", "looks like the project's scene CSV: try --format scene"),
])
def test_a_wrong_format_suggests_the_one_that_fits(tmp_path, capsys, fmt, source, hint):
    line = convert_error(capsys, "--format", fmt, source, "--out", tmp_path / "b")
    assert hint in line, line


def test_a_pair_csv_given_as_a_recording_is_named_a_pair(tmp_path, capsys):
    pair = load_pairs([FIXTURES / "pairs"])[0]
    write_pair_csv(pair, tmp_path / "pair.csv")
    line = convert_error(capsys, "--format", "ngsim", tmp_path / "pair.csv", "--out", tmp_path / "b")
    assert "looks like a car-following pair CSV: try drs_simulate or drs_calibrate" in line, line


def test_no_hint_where_the_format_fits_or_the_user_mapped(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text((FIXTURES / "paper_layout.csv").read_text().replace("\n7,0.0,", "\n7,0.0x,", 1))
    line = convert_error(capsys, "--format", "csv", bad, "--out", tmp_path / "b")
    assert "looks like" not in line and "not a finite number" in line
    line = convert_error(capsys, "--format", "csv", FIXTURES / "interaction_tracks.csv", "--column", "id=nope",
                         "--out", tmp_path / "b")
    assert "looks like" not in line and "missing column 'nope'" in line


# --- 5. a recording's two clocks --------------------------------------------------------------------------

def test_info_shows_the_log_time_and_the_stamps_of_a_live_recording(tmp_path, capsys):
    # Received at wall-clock time 1797599336 s, stamped with the data's own 1.1-2.0 s, as `drs_bag record` of
    # a played bag writes it.
    types = rosbags_types()
    frame = VehicleFrame.from_arrays(id=[1], x=[0.0], y=[0.0], yaw=[0.0], v=[10.0], a=[0.0], length=[4.5],
                                     width=[1.8])
    with write_bag(tmp_path / "rec") as bag:
        bag.add_topic(OBJECTS_TOPIC)
        for k in range(10):
            stamp_ns = 1_100_000_000 + k * 100_000_000
            bag.write(OBJECTS_TOPIC, 1_797_599_336_000_000_000 + stamp_ns,
                      frame_to_message("cloud", frame, stamp_ns, "map", types))
    assert run("drs_bag", bag_cli.main, ["info", str(tmp_path / "rec")]) == 0
    text = capsys.readouterr().out
    assert "duration:  0.9 s (log time from 1797599337.1 s)" in text, text
    assert "stamped:   objects 1.1-2.0 s (header.stamp, the time replay uses)" in text
    assert run("drs_bag", bag_cli.main, ["info", str(tmp_path / "rec"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["objects_stamps_s"] == [1.1, 2.0] and info["start_s"] == pytest.approx(1797599337.1)


# --- 6. the newcomer's set-up -----------------------------------------------------------------------------

def test_make_bags_without_the_data_folder_says_which_file_and_how(tmp_path):
    res = subprocess.run(["make", "-s", "-j1", "bags", f"SHARED={tmp_path / 'nowhere'}"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120, env={"PATH": "/usr/bin:/bin"})
    assert res.returncode != 0
    first = res.stderr.strip().splitlines()[0]
    assert first == (f"make bags: {tmp_path / 'nowhere'}/sumo_highway/01_tracks.csv not found; give the folder of "
                     "the shipped data with make bags SHARED=DIR")
    assert not (ROOT / "bags" / "nowhere").exists()


def test_the_readme_says_where_the_commands_are_and_how_to_give_the_data_folder():
    text = (ROOT / "README.md").read_text()
    setup = text.split("## What")[0]      # the introduction and the two commands: what a newcomer reads first
    assert ". .venv/bin/activate" in setup and 'export PATH="$PWD/.venv/bin:$PATH"' in setup
    assert "make bags SHARED=DIR" in setup
