"""One leg's quadruped_msgs records as CDR bytes, without rclpy's message conversion.

The high-rate topics of the graph (leg states, joint commands, phase states, modulations) are the
fixed-size quadruped_msgs types: a std_msgs/Header (its frame_id fixed per type and leg: interface.frame_id), the
leg's name, then numbers only (docs/interfaces.md).
Converting such a message between Python and C costs more than the rest of a control step (publish
13-19 us, take 26 us, against 3-5 us and 4 us as bytes, docs/benchmark.md), so the nodes publish and
take them serialized (rclpy's ``publish(bytes)`` and ``raw=True``).

``Record(msg_type, leg)`` writes exactly the bytes Fast DDS carries for that message (CDR, little
endian, XCDR1 encapsulation, padding zeroed: quadruped_runtime.cdr), so subscribers that take objects,
the recorder and every bag reader see the same standard message. Its values are the message's numbers
in field order (``fields``: 'joints[0].position', ..., or 'stance', 'phi', ...). ``decode`` takes only
messages of this record's leg in this layout; anything else (another leg, big-endian CDR, a foreign
writer's extra bytes) returns None and the caller takes the slow, fully checked path with the
deserialized message.
"""
from __future__ import annotations

import struct

from quadruped_description.interface import frame_id

from .cdr import Template
from .stamps import NS

_CODE = {"boolean": "?", "octet": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
         "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q", "float": "f", "double": "d"}
_STAMP = struct.Struct("<iI")


class Record:
    def __init__(self, msg_type, leg: str):
        from std_msgs.msg import Header
        tpl = Template(msg_type(header=Header(frame_id=frame_id(msg_type.__name__, leg)), leg=leg))
        leaves = sorted((v, path) for path, v in tpl.leaves.items() if not path.startswith("header."))
        if tpl.offsets.get("header.stamp.sec") != 0:
            raise ValueError(f"{msg_type.__name__}: a record starts with its header")
        self.fields, fmt, at = [], "<", leaves[0][0][0]
        self.values_at = 4 + at
        for (off, typename, count), path in leaves:
            fmt += "x" * (off - at) + _CODE[typename] * count
            self.fields += [path] if count == 1 else [f"{path}[{k}]" for k in range(count)]
            at = off + struct.calcsize("<" + _CODE[typename]) * count
        self._values = struct.Struct(fmt)
        self._buf = bytearray(tpl.data())
        self.size = len(self._buf)
        frame = frame_id(msg_type.__name__, leg).encode()
        self._frame = struct.pack("<I", len(frame) + 1) + frame + b"\0"     # header.frame_id: its length, its bytes
        self._name = struct.pack("<I", len(leg) + 1) + leg.encode() + b"\0"  # the leg's name, after padding
        self._name_at = self._buf.index(self._name, 12 + len(self._frame))
        self.type = msg_type

    def encode(self, stamp_ns: int, values) -> bytes:
        """The serialized message: stamp (integer ns) and the values in the order of ``fields``."""
        _STAMP.pack_into(self._buf, 4, stamp_ns // NS, stamp_ns % NS)
        self._values.pack_into(self._buf, self.values_at, *values)
        return bytes(self._buf)

    def decode(self, data: bytes):
        """(stamp ns, values in the order of ``fields``) of a message of this leg and layout; else None."""
        if (len(data) < self.size or data[1] != 0x01 or data[12:12 + len(self._frame)] != self._frame
                or data[self._name_at:self._name_at + len(self._name)] != self._name):
            return None                 # (rclpy's serialize_message can leave bytes after the last field)
        sec, nanosec = _STAMP.unpack_from(data, 4)
        return sec * NS + nanosec, self._values.unpack_from(data, self.values_at)

    def values_of(self, msg) -> list:
        """The values of a message object, in the order of ``fields``."""
        out = []
        for f in self.fields:
            v = msg
            for part in f.replace("]", "").replace("[", ".").split("."):
                v = v[int(part)] if part.isdigit() else getattr(v, part)
            out.append(v)
        return out
