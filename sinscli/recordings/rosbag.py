"""ROS 1 and ROS 2 bags: one ``sensor_msgs/msg/Imu`` topic as the columns of a recording.

Read through the optional ``rosbags`` library (``pip install 'sinscli[ros]'``): a ROS 1
``.bag`` file, or a ROS 2 bag (its folder with ``metadata.yaml``, or one ``.db3`` / ``.mcap``
storage file). No ROS install is needed.

Fields and units are fixed by the message (REP 103, REP 145): ``angular_velocity`` rad/s,
``linear_acceleration`` m/s², in the IMU's own frame (x forward, y left, z up by REP 103;
stored as the bag's x, y, z, not renamed). Each message's time is its ``header.stamp``
(``sec`` and ``nanosec`` as int64 ns, exact); only when every header stamp of the topic is
zero (a driver that never stamps) is the bag's receive time used instead, said in the
metadata (``rosbag.time``) and the command's summary. The stamps then go through the same
checks as a CSV time column (:mod:`.time_base`: order, jitter, gaps).

The ``orientation`` field (the driver's own attitude estimate, absent when
``orientation_covariance[0] == -1``) is counted in the metadata but not imported: the record's
reference attitude is another system's, and REP 103's body frame has no sinscli convention.

A bag needs no mapping; a mapping given with it (``format: rosbag``) may set only the keys in
:data:`BAG_KEYS` (the topic, sections, schedule, sensor ranges, time-base tolerance).
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from sinscli.errors import ArtefactError, ConfigError, SinsError
from sinscli.recordings.mapping import single_mapping
from sinscli.recordings.sources import NpzSource

IMU_TYPE = "sensor_msgs/msg/Imu"
#: what a bag mapping may not set, because the message fixes it
FIXED = {"columns": {"gyro": ["angular_velocity"], "accel": ["linear_acceleration"],
                     "time": "stamp"},
         "gyro_unit": "rad/s", "accel_unit": "m/s^2", "time_unit": "ns", "format": "rosbag"}
#: keys a mapping of a bag may give
BAG_KEYS = ("format", "topic", "sections_json", "schedule", "schedule_overrides",
            "static_factor", "gyro_range", "gyro_range_deg_s", "accel_range_g", "saturation",
            "saturation_fraction", "time_base", "sort", "frame", "description", "source")
#: the mapping named in messages when a bag is imported without one
NO_MAPPING = "MAP.yaml (none given)"
#: peak import memory per message of the topic, bytes: measured 250 B (peak resident set of
#: `sinscli import` of a 200 000-message bag less that of a 1 000-message one), 4x kept
BYTES_PER_MESSAGE = 1024
EXTRA = "reading ROS bags needs the optional extra: pip install 'sinscli[ros]'"


def bag_mapping_dict(raw: dict | None, where: str) -> dict:
    """A bag's mapping as a single-file mapping's YAML: the keys given over :data:`FIXED`.

    Raises
    ------
    ConfigError
        A key the message fixes (columns, units, a sample rate, a CSV dialect, a reference).
    """
    raw = dict(raw or {})
    bad = [k for k in raw if k not in BAG_KEYS]
    if bad:
        raise ConfigError(f"{where}: key {bad[0]!r} does not apply to a ROS bag "
                          "(sensor_msgs/Imu fixes the fields, units and time stamps, REP 145); "
                          f"a bag's mapping may give {', '.join(BAG_KEYS)}", key=bad[0])
    if raw.get("format", "rosbag") != "rosbag":
        raise ConfigError(f"{where}: format {raw['format']!r} for a ROS bag; give format: "
                          "rosbag or leave it out", key="format")
    return {**raw, **FIXED}


def _rosbags():
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise ConfigError(EXTRA) from None
    return AnyReader, Stores, get_typestore


def _open(path: Path):
    """An opened ``AnyReader`` (the caller closes it); a file that is no bag refused."""
    AnyReader, Stores, get_typestore = _rosbags()
    if not path.exists():
        raise ArtefactError(f"{path}: no such file or folder")
    # older ROS 2 bags (before Iron) store no message definitions: the standard ones assumed
    reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
    try:
        reader.open()
    except Exception as exc:       # rosbags raises several kinds for a file that is no bag
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ArtefactError(f"{path}: not a readable ROS bag ({first})") from None
    return reader


def _imu_topics(topics: dict) -> list[str]:
    return sorted(n for n, info in topics.items() if info.msgtype == IMU_TYPE)


def choose_topic(path: Path, topics: dict, topic: str | None) -> str:
    """The IMU topic to read: ``topic``, or the bag's only ``sensor_msgs/msg/Imu`` one.

    Raises
    ------
    ArtefactError
        No such topic, a topic of another type, no or several IMU topics without a choice.
    """
    imu = _imu_topics(topics)
    listed = ", ".join(imu) if imu else "none"
    if topic is not None:
        if topic not in topics:
            raise ArtefactError(f"{path}: no topic {topic!r} (sensor_msgs/msg/Imu topics in "
                                f"the bag: {listed})")
        if topics[topic].msgtype != IMU_TYPE:
            raise ArtefactError(f"{path}: topic {topic!r} is of type "
                                f"{topics[topic].msgtype}, not {IMU_TYPE} (IMU topics in the "
                                f"bag: {listed})")
        return topic
    if not imu:
        kinds = ", ".join(f"{n} ({i.msgtype})" for n, i in sorted(topics.items())) or "none"
        raise ArtefactError(f"{path}: no {IMU_TYPE} topic in the bag (topics: {kinds})")
    if len(imu) > 1:
        raise ArtefactError(f"{path}: {len(imu)} {IMU_TYPE} topics ({listed}); choose one "
                            "with <<topic>> (mapping key topic)")
    return imu[0]


class RosbagSource(NpzSource):
    """One IMU topic of a bag as arrays: ``angular_velocity``, ``linear_acceleration``
    (N, 3), ``orientation`` (N, 4, x y z w), ``header.stamp`` and ``receive_time`` (N,)
    int64 ns, and ``stamp``: the header stamps, or the receive times when those are all
    zero. ``info`` is the ``rosbag`` metadata."""

    noun = "field"

    def __init__(self, path: Path, topic: str | None):
        self.where = str(path)
        reader = _open(Path(path))
        try:
            self.topic = choose_topic(path, reader.topics, topic)
            self.arrays, self.info = _read(reader, path, self.topic)
        finally:
            reader.close()
        self.n_rows = len(self.arrays["stamp"])

    def row(self, i):
        return f"message {i}"

    def shown(self, name):
        return self.info["time"].split(" (")[0] if name == "stamp" else name

    def time_source(self, name, unit):
        return f"{self.info['time']} of topic {self.topic!r} (ns)"


#: the 37 float64 after an Imu's header: orientation (4), its covariance (9), angular
#: velocity (3), its covariance (9), linear acceleration (3), its covariance (9)
_FLOATS = struct.Struct("<37d")
_Q, _Q_COV, _W, _F = slice(0, 4), 4, slice(13, 16), slice(25, 28)


def _ros1(raw) -> tuple[int, int, tuple] | None:
    """An Imu in ROS 1's serialisation (little-endian; header seq, secs, nsecs, frame_id),
    or None when its length is not that layout's (then rosbags decodes it)."""
    if len(raw) < 16:
        return None
    _, sec, nsec, n = struct.unpack_from("<4I", raw, 0)
    if len(raw) != 16 + n + _FLOATS.size:
        return None
    return sec, nsec, _FLOATS.unpack_from(raw, 16 + n)


def _cdr(raw) -> tuple[int, int, tuple] | None:
    """An Imu in little-endian CDR (ROS 2: encapsulation 00 01; header sec, nanosec,
    frame_id with its NUL; the floats aligned to 8), or None for another encoding or
    length."""
    if len(raw) < 16 or bytes(raw[:2]) != b"\x00\x01":
        return None
    sec, nsec, n = struct.unpack_from("<iII", raw, 4)
    at = (12 + n + 7) // 8 * 8
    if len(raw) != 4 + at + _FLOATS.size:
        return None
    return sec, nsec, _FLOATS.unpack_from(raw, 4 + at)


def _fields(m) -> tuple[int, int, tuple]:
    """The same from a message rosbags decoded."""
    o, w, f = m.orientation, m.angular_velocity, m.linear_acceleration
    vals = ((o.x, o.y, o.z, o.w, *m.orientation_covariance, w.x, w.y, w.z,
             *m.angular_velocity_covariance, f.x, f.y, f.z, *m.linear_acceleration_covariance))
    return m.header.stamp.sec, m.header.stamp.nanosec, vals


def _read(reader, path: Path, topic: str) -> tuple[dict, dict]:
    conns = [c for c in reader.connections if c.topic == topic]
    n = sum(c.msgcount for c in conns)
    vals = np.empty((n, _FLOATS.size // 8))
    sec, nsec, recv = (np.empty(n, dtype=np.int64) for _ in range(3))
    # the message's fixed layout read straight from its bytes (rosbags' decoding of every
    # message costs 50 us each); a message in another layout is decoded by rosbags
    fast = _cdr if reader.is2 else _ros1
    k = 0
    for conn, t_recv, raw in reader.messages(connections=conns):
        if k == n:                          # an index that undercounts: grow
            vals = np.concatenate([vals, np.empty_like(vals)])
            sec, nsec, recv = (np.concatenate([a, np.empty_like(a)]) for a in (sec, nsec, recv))
            n *= 2
        got = fast(raw)
        sec[k], nsec[k], vals[k] = got if got is not None else _fields(
            reader.deserialize(raw, conn.msgtype))
        recv[k] = t_recv
        k += 1
    if k == 0:
        raise ArtefactError(f"{path}: topic {topic!r} has no messages")
    vals, recv = vals[:k], recv[:k]
    stamp = sec[:k] * 1_000_000_000 + nsec[:k]
    header = bool(np.any(stamp != 0))
    no_orientation = int(np.count_nonzero(vals[:, _Q_COV] == -1.0))
    # copies: the covariances are not kept
    arrays = {"angular_velocity": vals[:, _W].copy(), "linear_acceleration": vals[:, _F].copy(),
              "orientation": vals[:, _Q].copy(),
              "header.stamp": stamp, "receive_time": recv,
              "stamp": stamp if header else recv}
    info = {"topic": topic, "msgtype": IMU_TYPE, "messages": k,
            "bag": "ROS 1" if not reader.is2 else "ROS 2",
            "time": ("header.stamp" if header else
                     "receive time (every header.stamp is zero)"),
            "orientation": {"messages_with": int(k - no_orientation),
                            "messages_without": int(no_orientation),
                            "imported": False,
                            "why": "the driver's own estimate, not another system's "
                                   "reference; REP 103's body frame (x forward, y left, z "
                                   "up) has no sinscli convention"},
            "body_axes": "as in the bag (REP 103: x forward, y left, z up), not renamed",
            "units": "REP 145: angular_velocity rad/s, linear_acceleration m/s^2"}
    return arrays, info


def memory_needed(path: Path) -> tuple[float, str]:
    """Peak memory of importing a bag (bytes) and what it was estimated from: the messages
    of its IMU topics (the bag's index or metadata, no message read) times
    :data:`BYTES_PER_MESSAGE`."""
    reader = _open(Path(path))
    try:
        n = sum(reader.topics[t].msgcount for t in _imu_topics(reader.topics))
    finally:
        reader.close()
    return n * BYTES_PER_MESSAGE, f"{n} sensor_msgs/Imu message(s)"


def says_rosbag(mapping_path: Path | None) -> bool:
    """Whether a mapping file declares ``format: rosbag`` (refused for a file not named as a
    bag: rosbags tells the bag's kind by its name)."""
    if mapping_path is None or not Path(mapping_path).is_file():
        return False
    from sinscli.io.yaml_io import read_yaml

    try:
        raw = read_yaml(mapping_path)
    except SinsError:                  # the import proper reports what is wrong with it
        return False
    return isinstance(raw, dict) and raw.get("format") == "rosbag"


def load_bag_mapping(mapping_path: Path | None, topic: str | None):
    """A bag's mapping: the file's keys (:func:`bag_mapping_dict`) or none, and the topic
    chosen (``topic`` over the file's ``topic``); returns ``(Mapping, name for messages)``."""
    import dataclasses

    raw, mp = {}, NO_MAPPING
    if mapping_path is not None:
        from sinscli.io.yaml_io import read_yaml

        mp = str(mapping_path)
        raw = read_yaml(mapping_path)
    mapping = single_mapping(bag_mapping_dict(raw, mp), mp)
    if topic is not None:
        mapping = dataclasses.replace(mapping, topic=topic)
    return mapping, mp
