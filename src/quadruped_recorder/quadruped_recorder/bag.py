"""rosbag2-compatible MCAP bags, written and read with the `mcap` library (no rclpy).

Layout as rosbag2's MCAP storage writes it (Jazzy, metadata version 9): a bag
directory holding ``<name>_0.mcap`` and ``metadata.yaml``; MCAP profile ``ros2``,
schemas ``pkg/msg/Type`` in ``ros2msg`` encoding (the .msg text with its dependencies),
``cdr`` messages, channel metadata ``offered_qos_profiles`` and ``topic_type_hash``,
chunked and zstd-compressed. Every write of the MCAP writer (a whole chunk) is flushed
to the OS at once, so after a SIGKILL every chunk already written stays readable
(``read_messages`` stops at the torn tail).
"""
from __future__ import annotations

import copy
import hashlib
import heapq
import importlib
import json
import os
import shutil
import struct
import sys
import tempfile
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.stream_reader import StreamReader
from mcap.records import Channel, Message, Schema
from mcap.writer import CompressionType, Writer
from quadruped_description.timebase import NS, seconds

SEPARATOR = "=" * 80
PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
              "uint32", "int64", "uint64", "string", "wstring"}


def _share_dirs():
    dirs = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return [os.path.join(d, "share") for d in dirs] + [os.path.join(sys.prefix, "share")]


def _find(pkg: str, kind: str, name: str, ext: str) -> Path:
    for share in _share_dirs():
        p = Path(share, pkg, kind, name + ext)
        if p.is_file():
            return p
    raise FileNotFoundError(f"no {pkg}/{kind}/{name}{ext} under {', '.join(_share_dirs())}")


def _field_type(line: str, pkg: str) -> str | None:
    line = line.split("#", 1)[0].strip()
    if not line:
        return None
    parts = line.split()
    if len(parts) < 2 or "=" in parts[1] or (len(parts) > 2 and parts[2].startswith("=")):
        return None  # constant
    t = parts[0].split("[", 1)[0].split("<=", 1)[0]
    if t in PRIMITIVES:
        return None
    if t == "Header":
        return "std_msgs/msg/Header"
    if "/" not in t:
        return f"{pkg}/msg/{t}"
    a, b = t.split("/", 1)
    return f"{a}/msg/{b}" if "/" not in b else t


# Standard definitions of types a bag may hold although their package is not installed here
# (tf2_msgs is not on PyPI): the .msg text as the package ships it.
STANDARD_DEFINITIONS = {"tf2_msgs/msg/TFMessage": "geometry_msgs/TransformStamped[] transforms\n"}
# their fields for the type hash: (name, REP-2011 type id, nested type); 145 = unbounded sequence of a message
_STANDARD_FIELDS = {"tf2_msgs/msg/TFMessage": [("transforms", 145, "geometry_msgs/msg/TransformStamped")]}


def _rihs01(description: dict) -> str:
    """REP-2011's type hash of a type description (what rosidl computes: no default values, this JSON)."""
    d = copy.deepcopy(description)
    for t in [d["type_description"]] + d["referenced_type_descriptions"]:
        for f in t["fields"]:
            f.pop("default_value", None)
    text = json.dumps(d, skipkeys=False, ensure_ascii=True, check_circular=True, allow_nan=False, indent=None,
                      separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode()).hexdigest()


def _standard_hash(type_name: str) -> str:
    """The type hash of a STANDARD_DEFINITIONS type, from the installed descriptions of its fields' types."""
    fields, refs = [], {}
    for name, type_id, nested in _STANDARD_FIELDS[type_name]:
        fields.append({"name": name, "type": {"type_id": type_id, "capacity": 0, "string_capacity": 0,
                                              "nested_type_name": nested}, "default_value": ""})
        pkg, _, n = nested.split("/")
        tdm = json.loads(_find(pkg, "msg", n, ".json").read_text())["type_description_msg"]
        refs[nested] = tdm["type_description"]
        refs.update({r["type_name"]: r for r in tdm["referenced_type_descriptions"]})
    return _rihs01({"type_description": {"type_name": type_name, "fields": fields},
                    "referenced_type_descriptions": [refs[k] for k in sorted(refs)]})


def message_class(type_name: str):
    """The Python class of 'pkg/msg/Type' (its package must be installed)."""
    pkg, sub, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{sub}"), name)


def schema_text(type_name: str) -> str:
    """The ros2msg schema of ``pkg/msg/Type``: its .msg text then each dependency once."""
    pkg, _, name = type_name.split("/")
    main = STANDARD_DEFINITIONS.get(type_name) or _find(pkg, "msg", name, ".msg").read_text()
    seen, order = set(), []

    def visit(text, p):
        for line in text.splitlines():
            dep = _field_type(line, p)
            if dep and dep not in seen:
                seen.add(dep)
                dpkg, _, dname = dep.split("/")
                dtext = _find(dpkg, "msg", dname, ".msg").read_text()
                order.append((dep, dtext))
                visit(dtext, dpkg)

    visit(main, pkg)
    out = main.rstrip("\n") + "\n"
    for dep, text in order:
        out += f"{SEPARATOR}\nMSG: {dep.replace('/msg/', '/')}\n{text.rstrip(chr(10))}\n"
    return out


def type_hash(type_name: str) -> str:
    if type_name in _STANDARD_FIELDS:
        try:
            return _standard_hash(type_name)
        except (FileNotFoundError, KeyError, ValueError):
            return ""
    pkg, _, name = type_name.split("/")
    try:
        d = json.loads(_find(pkg, "msg", name, ".json").read_text())
        return next(h["hash_string"] for h in d["type_hashes"] if h["type_name"] == type_name)
    except (FileNotFoundError, StopIteration, KeyError, ValueError):
        return ""


def qos_entry(history: str, depth: int, reliability: str, durability: str, deadline_ns: int, lifespan_ns: int,
              liveliness: str, lease_ns: int, avoid_ros_namespace_conventions: bool = False) -> dict:
    """One publisher's offered QoS as rosbag2 (metadata version 9) serialises it: policies by their rmw names
    ('keep_last', 'unknown', 'best_effort', ...), durations as {sec, nsec} (infinite: rmw's 9223372036 s,
    854775807 ns). From discovery, history is 'unknown' and depth 0: DDS does not announce them."""
    def duration(ns: int) -> dict:
        sec, nsec = divmod(int(ns), NS)
        return {"sec": sec, "nsec": nsec}
    return {"history": history, "depth": int(depth), "reliability": reliability, "durability": durability,
            "deadline": duration(deadline_ns), "lifespan": duration(lifespan_ns), "liveliness": liveliness,
            "liveliness_lease_duration": duration(lease_ns),
            "avoid_ros_namespace_conventions": bool(avoid_ros_namespace_conventions)}


def stamp_of(data: bytes, offset: int = 4) -> int | None:
    """Header/Time stamp (ns) at ``offset`` of a little-endian CDR message: 4 for types that begin with one,
    8 for a sequence whose elements do (tf2_msgs/TFMessage: its first transform's; none when it is empty)."""
    if len(data) < offset + 8 or data[1] != 0x01 or (offset == 8 and struct.unpack_from("<I", data, 4)[0] == 0):
        return None
    sec, nsec = struct.unpack_from("<iI", data, offset)
    return sec * NS + nsec


class _FlushedFile:
    """A buffered file flushed after every write: whole chunks reach the OS as they are made."""

    def __init__(self, path):
        self._f = open(path, "wb")

    def write(self, data) -> int:
        n = self._f.write(data)
        self._f.flush()
        return n

    def flush(self):
        self._f.flush()

    def tell(self) -> int:
        return self._f.tell()

    def close(self):
        self._f.close()


class BagWriter:
    """Write one rosbag2-style MCAP bag into directory ``path`` (which must not exist or be empty).

    Messages are written in log-time order: each waits in a reorder buffer until a message
    ``reorder_window_ns`` of log time later has come (messages arrive in the order their
    publishers' processes send them, not in sim-time order), so chunks follow one another in
    time and a reader in file order sees time go forward. One that comes later than the window
    (a stalled machine) is written at once, counted in ``late``, and ``close`` then rewrites the
    file in order; ``close`` writes what is left.
    """

    def __init__(self, path, compression: str = "zstd", chunk_size: int = 256 * 1024,
                 reorder_window_ns: int = 500_000_000, chunk_period_ns: int = 250_000_000):
        self.dir = Path(path)
        if self.dir.exists() and any(self.dir.iterdir()):
            raise FileExistsError(f"bag directory {self.dir} exists and is not empty; refusing to overwrite it")
        self.dir.mkdir(parents=True, exist_ok=True)
        self.file_name = f"{self.dir.name}_0.mcap"
        self._f = _FlushedFile(self.dir / self.file_name)
        comp = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}[compression]
        self.compression = compression
        # a chunk ends at chunk_size bytes or once it spans chunk_period_ns of log time, whichever comes first,
        # so a SIGKILL loses at most the reorder window and one chunk period (`on_disk` counts the rest)
        self.chunk_size, self.chunk_period = chunk_size, chunk_period_ns
        self._w = Writer(self._f, chunk_size=1 << 62, compression=comp)
        self._chunk = (0, 0, None)   # the open chunk: messages, bytes, first log time
        self.on_disk = 0             # messages in finished chunks (readable after a SIGKILL)
        self._w.start(profile="ros2", library="quadruped_recorder (mcap python)")
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, dict] = {}   # topic -> {id, type, qos, count}
        self.first_ns = self.last_ns = None
        self.count = 0
        self.closed = False
        self.window = reorder_window_ns
        self._buffer = []            # heap of (log_ns, arrival, topic, data)
        self._arrivals = 0
        self._written_ns = -1        # log time of the last message written
        self._newest_ns = -1         # the latest log time that has come
        self.late = 0
        self.write_metadata()

    def add_topic(self, topic: str, type_name: str, qos: list):
        if topic in self.topics:
            return
        if type_name not in self._schemas:
            self._schemas[type_name] = self._w.register_schema(
                name=type_name, encoding="ros2msg", data=schema_text(type_name).encode())
        cid = self._w.register_channel(topic=topic, message_encoding="cdr", schema_id=self._schemas[type_name],
                                       metadata={"offered_qos_profiles": yaml.safe_dump(qos, sort_keys=False),
                                                 "topic_type_hash": type_hash(type_name)})
        self.topics[topic] = {"id": cid, "type": type_name, "qos": qos, "count": 0}

    def write(self, topic: str, data: bytes, log_ns: int):
        if log_ns < self._written_ns:      # later than the window: out of order, but not lost
            self.late += 1
            self._emit(topic, data, log_ns)
            return
        self._arrivals += 1
        heapq.heappush(self._buffer, (log_ns, self._arrivals, topic, data))
        self._newest_ns = max(self._newest_ns, log_ns)
        while self._buffer and self._buffer[0][0] <= self._newest_ns - self.window:
            t, _, tp, d = heapq.heappop(self._buffer)
            self._emit(tp, d, t)

    @property
    def received(self) -> int:
        """Messages handed to the writer: written, or waiting in the reorder buffer."""
        return self.count + len(self._buffer)

    def _flush(self):
        while self._buffer:
            t, _, tp, d = heapq.heappop(self._buffer)
            self._emit(tp, d, t)

    def _emit(self, topic: str, data: bytes, log_ns: int):
        t = self.topics[topic]
        t["count"] += 1
        self.count += 1
        self._w.add_message(channel_id=t["id"], log_time=log_ns, data=data, publish_time=log_ns,
                            sequence=t["count"])
        self._written_ns = max(self._written_ns, log_ns)
        n, size, start = self._chunk
        n, size, start = n + 1, size + len(data), log_ns if start is None else start
        if size >= self.chunk_size or log_ns - start >= self.chunk_period:
            self._w.flush()          # the chunk goes to the file (and the OS) now
            self.on_disk += n
            n, size, start = 0, 0, None
        self._chunk = (n, size, start)
        self.first_ns = log_ns if self.first_ns is None else min(self.first_ns, log_ns)
        self.last_ns = log_ns if self.last_ns is None else max(self.last_ns, log_ns)

    def write_metadata(self):
        text = self.metadata_yaml()
        tmp = self.dir / "metadata.yaml.tmp"
        tmp.write_text(text)
        os.replace(tmp, self.dir / "metadata.yaml")

    def metadata_yaml(self) -> str:
        """rosbag2's metadata.yaml (version 9) for what has been written so far."""
        first = self.first_ns or 0
        duration = (self.last_ns - first) if self.last_ns is not None else 0
        topics = [{"topic_metadata": {"name": name, "type": t["type"], "serialization_format": "cdr",
                                      "offered_qos_profiles": t["qos"], "type_description_hash": type_hash(t["type"])},
                   "message_count": t["count"]} for name, t in self.topics.items()]
        info = {"rosbag2_bagfile_information": {
            "version": 9, "storage_identifier": "mcap", "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": first}, "message_count": self.count,
            "topics_with_message_count": topics, "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": first},
                       "duration": {"nanoseconds": duration}, "message_count": self.count}],
            "custom_data": {"compression_inside_mcap": self.compression}, "ros_distro": "jazzy"}}
        # libyaml's emitter: the pure-Python one took ~40 ms a write, every 2 s, inside the recording process
        return yaml.dump(info, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False)

    def close(self):
        if self.closed:
            return
        self.closed = True
        self._flush()
        # rosbag2's MCAP storage keeps the bag's metadata inside the file too, so the file alone opens with it
        self._w.add_metadata("rosbag2", {"serialized_metadata": self.metadata_yaml()})
        self._w.finish()
        self._f.close()
        self.write_metadata()
        if self.late:        # some came later than the reorder window (a stalled machine): sort the file
            rewrite(self.dir)


def decoded(bag, topics=None):
    """(topic, log_time_ns, message) for every message of ``topics``, in file order, each decoded
    (mcap-ros2-support; one decoder per schema)."""
    from mcap_ros2.decoder import DecoderFactory

    factory, decoders = DecoderFactory(), {}
    for topic, schema, t, data in read_messages(bag, topics):
        dec = decoders.get(schema.id) or decoders.setdefault(schema.id, factory.decoder_for("cdr", schema))
        yield topic, t, dec(data)


def rewrite(bag) -> int:
    """Write a bag anew from its records, every message in log-time order (equal times keep their order), with
    its summary, the MCAP's metadata record and metadata.yaml: ``quadruped bag reindex`` (rosbag2's ``ros2 bag
    reindex``). Reads the file sequentially, so a bag whose recorder was killed (no summary, a torn last chunk)
    keeps every message of its complete chunks; the messages kept."""

    bag = Path(bag)
    src = mcap_path(bag)
    channels: dict[str, tuple] = {}
    records = [(t, topic, data) for topic, _, t, data in read_messages(bag, channels_out=channels)]
    tmp = Path(tempfile.mkdtemp(prefix="bag-", dir=bag.parent)) / bag.name
    w = BagWriter(tmp, reorder_window_ns=0)
    for topic, (type_name, qos) in channels.items():                   # every topic, in its order
        w.add_topic(topic, type_name, qos)
    records.sort(key=lambda r: r[0])                         # stable: equal times keep their order
    for t, name, data in records:
        w.write(name, data, t)
    w.close()
    for f in tmp.iterdir():                                  # rosbag2's file names: <bag>_0.mcap, metadata.yaml
        os.replace(f, bag / f.name)
    if src.name != w.file_name:                              # a bag directory renamed since it was recorded
        src.unlink()
    shutil.rmtree(tmp.parent)
    return len(records)


def mcap_path(bag) -> Path:
    """The .mcap file of a bag directory (or the file itself)."""
    p = Path(bag)
    if p.is_dir():
        files = sorted(p.glob("*.mcap"))
        if not files:
            raise FileNotFoundError(f"no .mcap file in {p}")
        return files[0]
    if not p.exists():
        raise FileNotFoundError(f"no bag at {p}")
    return p


def read_messages(bag, topics=None, channels_out: dict | None = None):
    """(topic, schema record, log_time_ns, cdr bytes) for every message, in file order.

    Reads the records sequentially, so a bag whose recorder was killed (no summary, a
    torn last chunk) is read up to its last complete chunk. ``channels_out`` (a dict) receives
    every channel's topic -> (type, offered QoS profiles), those without messages too.
    """
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    with open(mcap_path(bag), "rb") as f:
        reader = StreamReader(f, skip_magic=False)
        try:
            for rec in reader.records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                    if channels_out is not None:
                        channels_out[rec.topic] = (schemas[rec.schema_id].name if rec.schema_id in schemas else "",
                                                   yaml.safe_load(rec.metadata.get("offered_qos_profiles", "[]")) or [])
                elif isinstance(rec, Message):
                    ch = channels[rec.channel_id]
                    if topics is None or ch.topic in topics:
                        yield ch.topic, schemas[ch.schema_id], rec.log_time, rec.data
        except (McapError, EOFError, struct.error, ValueError):
            return  # torn tail after a kill: everything before it has been yielded


def info(bag) -> dict:
    """Topics with type and count, message count, start and duration (s), from the MCAP records."""
    topics: dict[str, dict] = {}
    channels: dict[str, tuple] = {}
    first = last = None
    for topic, schema, t, _ in read_messages(bag, channels_out=channels):
        d = topics.setdefault(topic, {"type": schema.name, "count": 0})
        d["count"] += 1
        first = t if first is None else min(first, t)
        last = t if last is None else max(last, t)
    for topic, (type_name, _) in channels.items():      # topics recorded but never published on
        topics.setdefault(topic, {"type": type_name, "count": 0})
    return {"path": str(mcap_path(bag)), "topics": topics, "message_count": sum(d["count"] for d in topics.values()),
            "start_s": seconds(first or 0), "duration_s": seconds((last - first) if first is not None else 0)}
