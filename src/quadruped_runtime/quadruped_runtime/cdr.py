"""Zeroed CDR padding for messages serialized by rclpy (needs rclpy's message classes, no node).

``rclpy.serialization.serialize_message`` leaves the alignment padding of the CDR stream as it finds
it in a freshly allocated buffer: four serializations of one JointState gave garbage bytes after its
strings, different from one process to the next. Fast DDS, which carries the same message between
processes, writes zeros there. ``zero_padding(msg, data)`` finds every padding gap from the message's
own field types (rosidl's SLOT_TYPES) and the lengths of its strings and sequences, and zeroes them, so
that a message delivered in-process has the very bytes a subscriber elsewhere receives, and two runs
record the same bag. Plain CDR (XCDR1), little or big endian: each primitive aligned to its size
(8 at most) from the start of the data, after the 4-byte encapsulation header; strings and sequences
start with a 4-byte length; the stream ends with its last field (rclpy's buffer can be longer, by its
size estimate: cut). If the walk does not end where the data does (a type it does not know, a
wide string), the bytes are returned as they are.
"""
from __future__ import annotations

import struct

from rosidl_parser.definition import (AbstractNestedType, AbstractSequence, AbstractString, AbstractWString, Array,
                                      BasicType, NamespacedType)

from quadruped_description.timebase import NS

_SIZE = {"boolean": 1, "octet": 1, "char": 1, "int8": 1, "uint8": 1, "int16": 2, "uint16": 2, "int32": 4,
         "uint32": 4, "int64": 8, "uint64": 8, "float": 4, "double": 8, "long double": 8}
_FIELDS: dict[type, list] = {}


class _Unknown(Exception):
    pass


def _fields(cls) -> list:
    f = _FIELDS.get(cls)
    if f is None:
        f = _FIELDS[cls] = [("_" + name, t) for name, t in zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES)]
    return f


def _align(off: int, a: int, gaps: list) -> int:
    pad = -off % a
    if pad:
        gaps.append((off, pad))
    return off + pad


def _walk(value, t, off: int, gaps: list, path: str = "", leaves: dict | None = None) -> int:
    """The offset after ``value`` (of rosidl type ``t``) placed at ``off``; its padding gaps appended to
    ``gaps`` and, with ``leaves``, (offset, type name, count) of each number (or contiguous array of numbers)
    by field path."""
    if isinstance(t, BasicType):
        a = _SIZE[t.typename]
        off = _align(off, a, gaps)
        if leaves is not None:
            leaves[path] = (off, t.typename, 1)
        return off + a
    if isinstance(t, AbstractWString):
        raise _Unknown(t)
    if isinstance(t, AbstractString):
        return _align(off, 4, gaps) + 4 + len(value.encode()) + 1
    if isinstance(t, NamespacedType):
        for slot, st in _fields(type(value)):
            off = _walk(getattr(value, slot), st, off, gaps, f"{path}.{slot[1:]}" if path else slot[1:], leaves)
        return off
    if isinstance(t, AbstractNestedType):
        if isinstance(t, AbstractSequence):
            off = _align(off, 4, gaps) + 4
            if len(value) == 0:
                return off
        elif not isinstance(t, Array):
            raise _Unknown(t)
        vt = t.value_type
        if isinstance(vt, BasicType):            # contiguous: one alignment for them all
            a = _SIZE[vt.typename]
            off = _align(off, a, gaps)
            if leaves is not None:
                leaves[path] = (off, vt.typename, len(value))
            return off + a * len(value)
        for i, v in enumerate(value):
            off = _walk(v, vt, off, gaps, f"{path}[{i}]", leaves)
        return off
    raise _Unknown(t)


def _layout(msg, leaves=None):
    gaps: list = []
    end = 0
    for slot, t in _fields(type(msg)):
        end = _walk(getattr(msg, slot), t, end, gaps, slot[1:], leaves)
    return end, gaps


def zero_padding(msg, data: bytes) -> bytes:
    """``data`` (``serialize_message(msg)``) with every CDR padding byte set to zero."""
    try:
        end, gaps = _layout(msg)
    except (_Unknown, KeyError, AttributeError, TypeError):
        return data
    size = 4 + end                    # as Fast DDS sends it: no padding after the last field
    if len(data) < size:
        return data                   # not the layout walked: leave it
    out = bytearray(data[:size])      # (rclpy's buffer can be longer than the stream: its size estimate)
    for start, n in gaps:
        out[4 + start:4 + start + n] = bytes(n)
    return bytes(out)


class Template:
    """A message whose shape never changes (the same strings, the same sequence lengths) as the CDR bytes
    Fast DDS would carry, with named places for its numbers: ``pack`` writes numbers into the bytes,
    ``data()`` returns them. What the simulator publishes every period costs a few struct packs instead
    of rclpy's conversion of a message object (Odometry: ~150 us here, most of it its two covariance
    arrays). Field paths as in Python: 'header.stamp.sec', 'pose.pose.position.x' (the first of the
    numbers that follow it contiguously), 'position' (a sequence's first element)."""

    def __init__(self, prototype):
        from rclpy.serialization import serialize_message

        self.leaves: dict[str, tuple] = {}
        end, _ = _layout(prototype, self.leaves)
        self.offsets = {path: leaf[0] for path, leaf in self.leaves.items()}
        self._buf = bytearray(zero_padding(prototype, serialize_message(prototype)))
        if len(self._buf) != 4 + end:
            raise ValueError(f"{type(prototype).__name__}: a layout this module does not know")

    def pack(self, path: str, fmt: str, *values):
        """``struct.pack_into('<' + fmt)`` the values at the field ``path``."""
        struct.pack_into("<" + fmt, self._buf, 4 + self.offsets[path], *values)

    def stamp(self, ns: int, path: str = "header.stamp.sec"):
        self.pack(path, "iI", *divmod(ns, NS))

    def data(self) -> bytes:
        return bytes(self._buf)
