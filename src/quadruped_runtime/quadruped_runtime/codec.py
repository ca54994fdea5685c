"""Labelled sensor_msgs/JointState records as CDR bytes, without rclpy's message conversion.

The high-rate topics of the graph (leg states, joint commands, phase states, modulations) are
``sensor_msgs/JointState`` records with fixed labels in ``name`` and the values in ``position``
(docs/interfaces.md). Converting such a message between Python and C costs more than the rest of
a control step (publish 13-19 us, take 26 us, against 3-5 us and 4 us as bytes, docs/benchmark.md),
so the nodes publish and take them serialized (rclpy's ``publish(bytes)`` and ``raw=True``).

``LabelledCodec`` writes exactly what rclpy's ``serialize_message`` writes for such a message
(CDR, little endian, ROS 2's XCDR1 encapsulation), so subscribers that take objects, the recorder
and every bag reader see the same standard message. Decoding checks that the labels are the
expected ones; anything else (other labels, velocity or effort given, another length, a foreign
publisher's message) is not decoded here: ``decode`` returns None and the caller takes the slow,
fully checked path with the deserialized message.
"""
from __future__ import annotations

import struct

import numpy as np

from .stamps import NS

_ENCAPSULATION = b"\x00\x01\x00\x00"    # CDR_LE, no options


def _string(out: bytearray, s: str, mask: bytearray):
    data = s.encode() + b"\x00"
    _uint32(out, len(data), mask)
    out += data
    mask += b"\x01" * len(data)
    _align(out, 4, mask)


def _uint32(out: bytearray, v: int, mask: bytearray):
    _align(out, 4, mask)
    out += struct.pack("<I", v)
    mask += b"\x01" * 4


def _align(out: bytearray, n: int, mask: bytearray):
    """CDR aligns relative to the payload, after the 4-byte encapsulation header; padding is 0
    when we write it, and not compared when we read (serializers leave it undefined)."""
    pad = (-(len(out) - 4)) % n
    out += b"\x00" * pad
    mask += b"\x00" * pad


class LabelledCodec:
    def __init__(self, names, frame_id: str = ""):
        self.names = list(names)
        out, mask = bytearray(_ENCAPSULATION), bytearray(b"\x00" * 4)
        out += b"\x00" * 8                      # header.stamp: sec (int32), nanosec (uint32)
        mask += b"\x00" * 8
        _string(out, frame_id, mask)            # header.frame_id
        _uint32(out, len(self.names), mask)     # name[]
        for n in self.names:
            _string(out, n, mask)
        _uint32(out, len(self.names), mask)     # position[]
        _align(out, 8, mask)
        self.values_at = len(out)
        out += b"\x00" * (8 * len(self.names))
        mask += b"\x00" * (8 * len(self.names))
        _uint32(out, 0, mask)                   # velocity[]: empty
        _uint32(out, 0, mask)                   # effort[]: empty
        self._buf = out
        self._values = np.frombuffer(self._buf, dtype="<f8", count=len(self.names), offset=self.values_at)
        # the bytes a matching message must have: every byte but the stamp, the values and padding,
        # as runs (start, end, bytes) compared slice by slice
        self._runs, start = [], None
        for i, m in enumerate(bytes(mask) + b"\x00"):
            if m and start is None:
                start = i
            elif not m and start is not None:
                self._runs.append((start, i, bytes(out[start:i])))
                start = None
        self.size = len(out)

    def encode(self, stamp_ns: int, values) -> bytes:
        """The serialized message: stamp (integer ns) and the values in label order."""
        struct.pack_into("<iI", self._buf, 4, stamp_ns // NS, stamp_ns % NS)
        self._values[:] = values
        return bytes(self._buf)

    def decode(self, data: bytes):
        """(stamp ns, values as a float64 array) of a message with exactly these labels; else None."""
        if len(data) < self.size:
            return None
        for a, b, expected in self._runs:
            if data[a:b] != expected:
                return None
        sec, nanosec = struct.unpack_from("<iI", data, 4)
        values = np.frombuffer(data, dtype="<f8", count=len(self.names), offset=self.values_at)
        return sec * NS + nanosec, values
