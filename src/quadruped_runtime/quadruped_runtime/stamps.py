"""builtin_interfaces/Time <-> integer nanoseconds: sim time is exact in ns (whole physics steps)."""
from builtin_interfaces.msg import Time
from quadruped_description.timebase import NS


def to_ns(t) -> int:
    return t.sec * NS + t.nanosec


def to_msg(ns: int) -> Time:
    return Time(sec=ns // NS, nanosec=ns % NS)
