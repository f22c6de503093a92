"""ROS bags: a sensor_msgs/Imu topic written by rosbags' own writers (ROS 1 .bag, ROS 2
sqlite3 and mcap) imports with one command and equals both the truth it was made from and
its `rostopic echo -p` CSV imported through configs/ros/rostopic_echo_imu_mapping.yaml;
the time base checks apply to its stamps; every refusal names the bag and the topic."""

import builtins
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from sinscli.cli.main import cli
from sinscli.io import read_table

rosbags = pytest.importorskip("rosbags")     # `make test` installs it (the test extra)
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CSV_MAP = REPO / "configs" / "ros" / "rostopic_echo_imu_mapping.yaml"
IMU = "sensor_msgs/msg/Imu"
GYRO, ACCEL = ["gyro_x", "gyro_y", "gyro_z"], ["accel_x", "accel_y", "accel_z"]
KINDS = ("ros1", "sqlite3", "mcap")


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def truth(n=400, fs=200.0, seed=3):
    """A turn at constant rates about a tilted axis with gravity on z (rad/s, m/s^2), a
    little noise so that the floats have all their digits; stamps from 1.7e18 ns at 200 Hz
    with +-20 us of jitter, received 1 to 3 ms later (int64 ns)."""
    rng = np.random.default_rng(seed)
    gyro = np.array([0.02, -0.01, 0.5]) + rng.normal(0, 1e-3, (n, 3))
    accel = np.array([0.0, 0.0, 9.80665]) + rng.normal(0, 1e-2, (n, 3))
    stamp = (1_700_000_000_123_456_789 + np.arange(n) * round(1e9 / fs)
             + rng.integers(-20_000, 20_000, n)).astype(np.int64)
    recv = stamp + rng.integers(1_000_000, 3_000_000, n)
    return {"gyro": gyro, "accel": accel, "stamp": stamp, "recv": recv,
            "orientation": None}


def _messages(store, tr, ros1):
    t = store.types
    Header, Time = t["std_msgs/msg/Header"], t["builtin_interfaces/msg/Time"]
    Quat, Vec = t["geometry_msgs/msg/Quaternion"], t["geometry_msgs/msg/Vector3"]
    no_q = np.array([-1.0] + [0.0] * 8)
    for k in range(len(tr["stamp"])):
        s = int(tr["stamp"][k])
        stamp = Time(sec=s // 10**9, nanosec=s % 10**9)
        header = (Header(seq=k, stamp=stamp, frame_id="imu_link") if ros1
                  else Header(stamp=stamp, frame_id="imu_link"))
        q = tr["orientation"]
        quat = Quat(x=0.0, y=0.0, z=0.0, w=1.0) if q is None else Quat(*q[k])
        yield int(tr["recv"][k]), t[IMU](
            header=header, orientation=quat,
            orientation_covariance=no_q if q is None else np.zeros(9),
            angular_velocity=Vec(*tr["gyro"][k]), angular_velocity_covariance=np.zeros(9),
            linear_acceleration=Vec(*tr["accel"][k]),
            linear_acceleration_covariance=np.zeros(9))


def write_bag(path, kind, topics, big_endian=False, bz2=False):
    """A bag of ``kind`` with ``topics``: name -> truth (an Imu topic), or name -> a
    message type (a connection of that type without messages); ``bz2``: ROS 1 chunks
    compressed."""
    ros1 = kind == "ros1"
    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    writer = (Writer1(path) if ros1 else
              Writer2(path, version=9, storage_plugin=StoragePlugin.SQLITE3 if kind == "sqlite3"
                      else StoragePlugin.MCAP))
    if bz2:
        writer.set_compression(Writer1.CompressionFormat.BZ2)
    with writer as w:
        for name, tr in topics.items():
            conn = w.add_connection(name, tr if isinstance(tr, str) else IMU, typestore=store)
            if isinstance(tr, str):
                continue
            for t_recv, msg in _messages(store, tr, ros1):
                data = (store.serialize_ros1(msg, IMU) if ros1 else
                        store.serialize_cdr(msg, IMU, little_endian=not big_endian))
                w.write(conn, t_recv, data)
    return path


def bag(tmp_path, kind, name="rec", **topics):
    return write_bag(tmp_path / (name + (".bag" if kind == "ros1" else "")), kind,
                     topics or {"/imu/data": truth()})


def rostopic_csv(path, tr):
    """What `rostopic echo -b BAG -p TOPIC` writes for these messages (ROS Noetic:
    str() of each field, times in integer ns, arrays flattened as NAME0..NAME8)."""
    def vec(name, keys):
        return [f"field.{name}.{k}" for k in keys]

    def cov(name):
        return [f"field.{name}_covariance{i}" for i in range(9)]

    head = (["%time", "field.header.seq", "field.header.stamp", "field.header.frame_id"]
            + vec("orientation", "xyzw") + cov("orientation")
            + vec("angular_velocity", "xyz") + cov("angular_velocity")
            + vec("linear_acceleration", "xyz") + cov("linear_acceleration"))
    lines = [",".join(head)]
    zeros = [str(0.0)] * 9
    for k in range(len(tr["stamp"])):
        row = ([str(int(tr["recv"][k])), str(k), str(int(tr["stamp"][k])), "imu_link",
                "0.0", "0.0", "0.0", "1.0", "-1.0"] + zeros[:8]
               + [str(v) for v in tr["gyro"][k]] + zeros
               + [str(v) for v in tr["accel"][k]] + zeros)
        lines.append(",".join(row))
    assert len(lines[1].split(",")) == len(head) == 4 + 4 + 9 + 3 + 9 + 3 + 9
    text = "\n".join(lines) + "\n"
    if path.name.endswith(".gz"):
        import gzip

        with open(path, "wb") as fh, gzip.GzipFile(fileobj=fh, mode="wb", mtime=0) as gz:
            gz.write(text.encode())
    else:
        path.write_text(text)
    return path


def write_examples(folder):
    """configs/ros/'s example: 200 messages of :func:`truth` on /imu/data as a ROS 1 bag
    (bz2 chunks) and its rostopic-echo CSV (gzip)."""
    tr = truth(n=200)
    write_bag(folder / "example_imu.bag", "ros1", {"/imu/data": tr}, bz2=True)
    rostopic_csv(folder / "example_imu.csv.gz", tr)
    return tr


def test_the_shipped_example_is_this_files_and_imports_to_its_truth(tmp_path):
    """configs/ros/example_imu.*: made by :func:`write_examples` (compared by content:
    the compressors' bytes may differ between library versions)."""
    import gzip
    import shutil

    tr = write_examples(tmp_path)
    shipped = CSV_MAP.parent
    assert gzip.decompress((tmp_path / "example_imu.csv.gz").read_bytes()) == \
        gzip.decompress((shipped / "example_imu.csv.gz").read_bytes())
    shutil.copy(shipped / "example_imu.bag", tmp_path / "shipped.bag")
    b, _ = imported(tmp_path / "shipped.bag")
    c, _ = imported(shipped / "example_imu.csv.gz", "--map", CSV_MAP,
                    out=tmp_path / "csv.parquet")
    for cols, key in ((GYRO, "gyro"), (ACCEL, "accel")):
        assert np.array_equal(b.data[cols].to_numpy(), tr[key])
        assert np.array_equal(c.data[cols].to_numpy(), tr[key])
    assert np.array_equal(b.data["t"].to_numpy(), c.data["t"].to_numpy())


def imported(path, *args, out=None):
    out = out or path.parent / (path.name + ".parquet")
    res = run("import", path, "-o", out, *args)
    assert res.exit_code == 0, res.output
    return read_table(out), res.output


@pytest.mark.parametrize("kind", KINDS)
def test_bag_equals_its_rostopic_csv_and_the_truth(tmp_path, kind):
    tr = truth()
    rec = bag(tmp_path, kind, **{"/imu/data": tr})
    csv = rostopic_csv(tmp_path / "imu.csv", tr)
    b, text = imported(rec)
    c, _ = imported(csv, "--map", CSV_MAP)
    assert np.array_equal(b.data["t"].to_numpy(), c.data["t"].to_numpy())
    assert b.meta["t0_s"] == c.meta["t0_s"] == tr["stamp"][0] / 1e9
    assert b.meta["t0"]["value"] == c.meta["t0"]["value"] == int(tr["stamp"][0])
    assert b.meta["sample_interval_s"] == c.meta["sample_interval_s"]
    for cols, key in ((GYRO, "gyro"), (ACCEL, "accel")):
        assert np.array_equal(b.data[cols].to_numpy(), c.data[cols].to_numpy())
        assert np.array_equal(b.data[cols].to_numpy(), tr[key])
    # t: the stamps less the first, integer ns subtracted exactly before the division
    assert np.array_equal(b.data["t"].to_numpy(), (tr["stamp"] - tr["stamp"][0]) / 1e9)
    assert b.meta["units"]["gyro_x"] == "rad/s" and b.meta["units"]["accel_z"] == "m/s^2"
    assert b.meta["format"] == "rosbag" and c.meta["format"] == "csv"
    info = b.meta["rosbag"]
    assert info["topic"] == "/imu/data" and info["messages"] == 400
    assert info["time"] == "header.stamp" and info["bag"] == ("ROS 1" if kind == "ros1"
                                                             else "ROS 2")
    assert info["orientation"] == {**info["orientation"], "messages_with": 0,
                                   "messages_without": 400, "imported": False}
    assert b.meta["time_base"]["source"] == "header.stamp of topic '/imu/data' (ns)"
    assert b.meta["sample_interval_s"] == pytest.approx(5e-3, rel=1e-5)
    assert "topic /imu/data (400 messages), time from header.stamp" in text
    assert "ref_q0" not in b.data


@pytest.mark.parametrize("kind", ("ros1", "big-endian CDR"))
def test_messages_decoded_by_rosbags_when_not_in_the_fixed_layout(tmp_path, kind,
                                                                  monkeypatch):
    from sinscli.recordings import rosbag

    tr = truth()
    if kind == "ros1":                 # as if every message had another layout
        monkeypatch.setattr(rosbag, "_ros1", lambda raw: None)
        rec = bag(tmp_path, "ros1", **{"/imu": tr})
    else:                              # a layout the fast path does not read
        rec = write_bag(tmp_path / "be", "sqlite3", {"/imu": tr}, big_endian=True)
    b, _ = imported(rec)
    assert np.array_equal(b.data[GYRO].to_numpy(), tr["gyro"])
    assert np.array_equal(b.data[ACCEL].to_numpy(), tr["accel"])
    assert np.array_equal(b.data["t"].to_numpy(), (tr["stamp"] - tr["stamp"][0]) / 1e9)
    assert b.meta["rosbag"]["orientation"]["messages_without"] == 400


def test_a_ros2_storage_file_alone_and_the_topic_chosen(tmp_path):
    rec = bag(tmp_path, "mcap", **{"/imu/data": truth(), "/imu/raw": truth(seed=4)})
    (mcap,) = rec.glob("*.mcap")
    b, _ = imported(mcap, "--topic", "/imu/raw")
    assert np.array_equal(b.data[GYRO].to_numpy(), truth(seed=4)["gyro"])
    m = tmp_path / "m.yaml"
    (tmp_path / "sections.json").write_text('{"turn": {"start": 100, "end": 300}}')
    m.write_text(yaml.safe_dump({"topic": "/imu/raw", "gyro_range_deg_s": 250,
                                 "time_base": {"jitter_tolerance": 0.3},
                                 "sections_json": "sections.json"}))
    b, text = imported(rec, "--map", m)
    assert b.meta["rosbag"]["topic"] == "/imu/raw" and b.meta["mapping"] == str(m)
    assert b.meta["time_base"]["jitter_tolerance"] == 0.3
    assert (b.data["section"] == "turn").sum() == 200 and "1 section(s)" in text
    b, _ = imported(rec, "--map", m, "--topic", "/imu/data", "--force")
    assert b.meta["rosbag"]["topic"] == "/imu/data"


def test_receive_time_only_when_every_header_stamp_is_zero(tmp_path):
    tr = truth()
    tr["recv"] = tr["stamp"].copy()
    tr["stamp"] = np.zeros_like(tr["stamp"])
    b, text = imported(bag(tmp_path, "ros1", **{"/imu": tr}))
    assert b.meta["rosbag"]["time"] == "receive time (every header.stamp is zero)"
    assert "time from receive time (every header.stamp is zero)" in text
    assert np.array_equal(b.data["t"].to_numpy(), (tr["recv"] - tr["recv"][0]) / 1e9)


def test_stamps_checked_as_a_time_column(tmp_path):
    tr = truth()
    tr["stamp"][[10, 11]] = tr["stamp"][[11, 10]]
    rec = bag(tmp_path, "sqlite3", **{"/imu": tr})
    res = run("import", rec, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and "goes back at message 11" in res.output
    assert "--sort" in res.output and not (tmp_path / "o.parquet").exists()
    b, _ = imported(rec, "--sort")
    assert b.meta["time_base"]["order"]["sorted"] is True
    assert np.array_equal(b.data["gyro_x"].to_numpy()[[10, 11]], tr["gyro"][[11, 10], 0])

    gap = truth()
    keep = np.r_[0:200, 210:400]
    gap = {k: (v[keep] if v is not None else None) for k, v in gap.items()}
    rec = bag(tmp_path, "ros1", name="gap", **{"/imu": gap})
    res = run("import", rec, "-o", tmp_path / "g.parquet")
    assert res.exit_code == 1 and "1 gap(s) in header.stamp of topic '/imu'" in res.output
    res = run("import", rec, "-o", tmp_path / "g.parquet", "--split-gaps")
    assert res.exit_code == 0, res.output
    assert [len(read_table(tmp_path / f"g.seg{k}.parquet").data) for k in (1, 2)] == [200, 190]


def test_orientation_counted_not_imported(tmp_path):
    tr = truth()
    tr["orientation"] = np.tile([0.0, 0.0, np.sin(0.1), np.cos(0.1)], (400, 1))
    b, text = imported(bag(tmp_path, "ros1", **{"/imu": tr}))
    assert b.meta["rosbag"]["orientation"]["messages_with"] == 400
    assert "ref_q0" not in b.data and "orientation in 400 message(s) not imported" in text


@pytest.mark.parametrize("kind", ("ros1", "sqlite3"))
def test_topic_refusals_name_the_bag_and_list_the_imu_topics(tmp_path, kind):
    rec = bag(tmp_path, kind, **{"/imu/a": truth(), "/imu/b": truth(seed=5),
                                 "/temp": "sensor_msgs/msg/Temperature",
                                 "/imu/empty": IMU})
    out = tmp_path / "o.parquet"
    cases = {(): f"{rec}: 3 sensor_msgs/msg/Imu topics (/imu/a, /imu/b, /imu/empty); choose "
                 "one with --topic (mapping key topic)",
             ("--topic", "/nope"): f"{rec}: no topic '/nope' (sensor_msgs/msg/Imu topics in "
                                   "the bag: /imu/a, /imu/b, /imu/empty)",
             ("--topic", "/temp"): f"{rec}: topic '/temp' is of type "
                                   "sensor_msgs/msg/Temperature, not sensor_msgs/msg/Imu",
             ("--topic", "/imu/empty"): f"{rec}: topic '/imu/empty' has no messages"}
    for args, message in cases.items():
        res = run("import", rec, "-o", out, *args)
        assert res.exit_code == 1, res.output
        assert message in res.output and "Traceback" not in res.output
        assert len(res.output.strip().splitlines()) == 1 and not out.exists()


def test_no_imu_topic_and_files_that_are_no_bags(tmp_path):
    rec = bag(tmp_path, "ros1", **{"/temp": "sensor_msgs/msg/Temperature"})
    res = run("import", rec, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1
    assert f"{rec}: no sensor_msgs/msg/Imu topic in the bag (topics: /temp " \
           "(sensor_msgs/msg/Temperature))" in res.output
    fake = tmp_path / "fake.bag"
    fake.write_text("t,gx\n0,1\n")
    res = run("import", fake, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and res.output.startswith(f"Error: {fake}: not a readable ROS bag")
    folder = tmp_path / "plain"
    folder.mkdir()
    res = run("import", folder, "--map", CSV_MAP, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and f"{folder}: is a folder, expected a CSV file" in res.output
    assert not (tmp_path / "o.parquet").exists()


def test_map_required_unless_a_bag_and_bag_mapping_keys(tmp_path):
    csv = rostopic_csv(tmp_path / "imu.csv", truth())
    res = run("import", csv, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 2 and "Missing option '--map'" in res.output
    res = run("import", csv, "--map", CSV_MAP, "--topic", "/imu", "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and "--topic is for a ROS bag" in res.output
    m = tmp_path / "m.yaml"
    m.write_text(yaml.safe_dump({"format": "rosbag"}))
    res = run("import", csv, "--map", m, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1
    assert f"{m}: format rosbag, but {csv} is not named as a bag" in res.output
    m.write_text(yaml.safe_dump({"gyro_unit": "deg/s"}))
    res = run("import", bag(tmp_path, "ros1"), "--map", m, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1
    assert f"{m}: key 'gyro_unit' does not apply to a ROS bag" in res.output


def test_rosbags_missing_names_the_extra(tmp_path, monkeypatch):
    rec = bag(tmp_path, "ros1")
    real = builtins.__import__

    def no_rosbags(name, *args, **kwargs):
        if name.split(".")[0] == "rosbags":
            raise ImportError(f"No module named {name!r}")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_rosbags)
    res = run("import", rec, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1, res.output
    assert res.output.strip() == ("Error: reading ROS bags needs the optional extra: "
                                  "pip install 'sinscli[ros]'")


def test_memory_estimated_from_the_bags_index(tmp_path, monkeypatch):
    from sinscli.recordings import rosbag

    rec = bag(tmp_path, "sqlite3", **{"/imu": truth(), "/t": "sensor_msgs/msg/Temperature"})
    assert rosbag.memory_needed(rec) == (400 * rosbag.BYTES_PER_MESSAGE,
                                         "400 sensor_msgs/Imu message(s)")
    monkeypatch.setenv("SINSCLI_MEMORY_LIMIT", "100K")
    res = run("import", rec, "-o", tmp_path / "o.parquet")
    assert res.exit_code == 1 and f"{rec}: 400 sensor_msgs/Imu message(s): the run " \
        "needs about" in res.output
