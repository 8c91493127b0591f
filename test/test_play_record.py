"""drs_bag play -> drs_bag record: two real processes in a private network namespace."""

from __future__ import annotations

import numpy as np
import pytest

from drs_ros.bag import BagError, read_bag
from drs_ros.bag.recover import recover_bag
from msg_adapters import cloud_to_array
from test.helpers import ROOT
from test.netns import requires_netns, run_in_netns

BAG = ROOT / "bags" / "sumo_highway"


def _messages(bag_dir, start_ns=None, end_ns=None):
    out: dict[str, list] = {}
    with read_bag(bag_dir) as bag:
        for topic, _stamp, msg in bag.messages():
            header_stamp = (msg.header.stamp if topic == "/drs/objects" else msg.clock)
            t = header_stamp.sec * 10**9 + header_stamp.nanosec
            if start_ns is not None and not (start_ns <= t <= end_ns):
                continue
            out.setdefault(topic, []).append((t, cloud_to_array(msg).copy() if topic == "/drs/objects" else None))
    return out


@requires_netns
@pytest.mark.parametrize("rate, duration", [(1.0, 12.0), (10.0, 60.0)], ids=["1x", "10x"])
def test_play_record_preserves_count_order_payload(tmp_path, rate, duration):
    out = tmp_path / "rec"
    res = run_in_netns(f"""
$PY -m drs_ros.cli.bag record --topics /drs/objects /clock --out {out} --idle-timeout 4 &
REC=$!
$PY -m drs_ros.cli.bag play {BAG} --rate {rate} --wait-for-subscribers 20 --playback-duration {duration}
wait $REC
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    with read_bag(BAG) as bag:
        start = bag.start_ns
    end = start + int(duration * 1e9)
    expected = _messages(BAG, start, end)
    got = _messages(out)
    assert set(got) == set(expected) == {"/drs/objects", "/clock"}
    for topic in expected:
        assert len(got[topic]) == len(expected[topic]), topic
        assert [t for t, _ in got[topic]] == [t for t, _ in expected[topic]], f"{topic}: order"
    for (_, a), (_, b) in zip(got["/drs/objects"], expected["/drs/objects"]):
        assert a.dtype == b.dtype
        for name in a.dtype.names:
            np.testing.assert_array_equal(a[name], b[name])


@requires_netns
def test_killed_recording_is_recovered_up_to_the_last_flush(tmp_path):
    # Three recorders of one playback are killed with SIGKILL at random times; each recovered bag holds the
    # played messages, in order and equal, from the first to at least the last one received 1 s before its kill.
    # The kill times count from each recorder's first flush (its MCAP file past the header), so that a slow
    # start of the playback on a loaded machine cannot make them land before any message.
    rng = np.random.default_rng(20261215)
    kills = np.sort(rng.uniform(0.3, 6.0, size=3)).round(2)
    recs = [tmp_path / f"rec{i}" for i in range(3)]
    start = "\n".join(f"$PY -m drs_ros.cli.bag record --topics /drs/objects /clock --out {r} & R{i}=$!"
                      for i, r in enumerate(recs))
    killers = "\n".join(
        f"(until [ $(stat -c %s {r}/{r.name}.mcap 2>/dev/null || echo 0) -gt 4096 ]; do sleep 0.02; done; "
        f"sleep {k}; date +%s.%N > {r}.killed; kill -9 $R{i}) &" for i, (r, k) in enumerate(zip(recs, kills)))
    res = run_in_netns(f"""
{start}
{killers}
$PY -m drs_ros.cli.bag play {BAG} --wait-for-subscribers 60 --subscribers 3 --playback-duration 12
wait
""", timeout=300, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    played = _messages(BAG)
    for rec, kill_after in zip(recs, kills):
        killed_ns = int(float(rec.with_suffix(".killed").read_text()) * 1e9)
        with pytest.raises(BagError, match="drs_bag recover"):
            with read_bag(rec):
                pass
        recovered = recover_bag(rec)
        with read_bag(rec) as bag:
            last_received_ns = bag.end_ns
        assert last_received_ns >= killed_ns - 10**9, f"killed after {kill_after} s: {recovered.summary()}"
        got = _messages(rec)
        for topic in ("/drs/objects", "/clock"):
            n = len(got[topic])
            assert n > 0 and [t for t, _ in got[topic]] == [t for t, _ in played[topic][:n]], topic
        for (_, a), (_, b) in zip(got["/drs/objects"], played["/drs/objects"]):
            np.testing.assert_array_equal(a, b)


@requires_netns
def test_play_says_what_the_graph_lacks_when_it_starts_unmatched(tmp_path):
    res = run_in_netns(f"""
$PY -m drs_ros.cli.bag play {BAG} --wait-for-subscribers 1 --wait-for-topics /drs/nobody --playback-duration 0.3
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "starting unmatched after 1 s" in res.stderr and "/drs/nobody has 0 publishers and 0 subscribers" in \
        res.stderr, res.stderr
