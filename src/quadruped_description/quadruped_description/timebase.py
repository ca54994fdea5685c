"""Sim time is integer nanoseconds, a whole number of physics steps; these convert, defined once.

``seconds`` multiplies by 1e-9 (not divides by 1e9): every trajectory the project has recorded was timed
this way, and the two differ in the last bit for some counts (tools/trajectory_hashes.py holds them).
"""
NS = 1_000_000_000      # nanoseconds per second


def seconds(ns: int) -> float:
    return ns * 1e-9


def nanoseconds(s: float) -> int:
    return round(s * 1e9)
