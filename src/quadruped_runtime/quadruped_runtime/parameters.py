"""Parameter tables: each node's parameters declared once, with range and description (no rclpy).

A node declares its table as ROS parameters (quadruped_runtime.ros_parameters);
config files and the in-process runner are validated against the same table.
"""
from __future__ import annotations

import keyword
import math
from dataclasses import dataclass, fields, make_dataclass


@dataclass(frozen=True)
class Param:
    """One parameter: its type is its default's (bool, str, int, float, or a list of them)."""
    name: str
    default: object
    description: str
    lo: float | None = None          # inclusive bounds for numbers (every element of an array)
    hi: float | None = None
    choices: tuple | None = None
    length: int | None = None        # arrays: required length
    open_lo: bool = False            # exclusive lower bound
    read_only: bool = False          # only settable at start-up

    def check(self, value):
        """Return the value converted to its type, or raise ValueError naming the parameter."""
        if isinstance(self.default, bool):
            if not isinstance(value, bool):
                raise ValueError(f"{self.name} must be true or false, got {value!r}")
            return value
        if isinstance(self.default, str) and self.choices is None:
            if not isinstance(value, str):
                raise ValueError(f"{self.name} must be a string, got {value!r}")
            return value
        if self.choices is not None and isinstance(self.default, list):
            if not isinstance(value, (list, tuple)) or not all(v in self.choices for v in value):
                raise ValueError(f"{self.name} = {value!r}: every item must be one of {', '.join(self.choices)}")
            return list(value)
        if isinstance(self.default, list) and self.default and isinstance(self.default[0], str) \
                and self.choices is None:
            if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
                raise ValueError(f"{self.name} must be a list of strings, got {value!r}")
            return list(value)
        if self.choices is not None:
            if value not in self.choices:
                raise ValueError(f"{self.name} = {value!r} is not one of {', '.join(map(str, self.choices))}")
            return value
        if self.length is not None:
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != self.length:
                raise ValueError(f"{self.name} must be a list of {self.length} numbers, got {value!r}")
            return [self._number(v) for v in value]
        return self._number(value)

    def _number(self, v):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{self.name} must be a number, got {v!r}")
        whole = isinstance(self.default, int) and not isinstance(self.default, bool)   # an integer parameter
        v = float(v)
        if whole and math.isfinite(v) and v != round(v):
            raise ValueError(f"{self.name} must be a whole number, got {v}")
        if not math.isfinite(v):
            raise ValueError(f"{self.name} must be finite, got {v}")
        low_bad = self.lo is not None and ((v <= self.lo) if self.open_lo else (v < self.lo))
        if low_bad or (self.hi is not None and v > self.hi):
            lo_b = "(" if self.open_lo else "["
            raise ValueError(f"{self.name} = {v:g} is outside {lo_b}{self.lo}, {self.hi}]")
        return int(v) if whole else v



def validate_values(table, values: dict, source: str) -> dict:
    """Defaults of ``table`` completed by ``values``; ValueError naming ``source`` and the bad key."""
    by_name = {p.name: p for p in table}
    out = {p.name: p.default for p in table}
    for key, value in values.items():
        if key not in by_name:
            raise ValueError(f"{source}: unknown parameter {key!r} (known: {', '.join(sorted(by_name))})")
        try:
            out[key] = by_name[key].check(value)
        except ValueError as e:
            raise ValueError(f"{source}: {e}") from None
    return out


class ParameterSet:
    """A parameter table's values, validated once and read as attributes (``p.T_sw``), frozen: what
    generate_parameter_library gives a C++ node as its parameter struct. A table's class comes from
    ``parameter_set``; arrays are tuples here, lists again in ``as_dict`` (what ROS and YAML take)."""
    TABLE: tuple = ()
    SOURCE = "parameters"

    @classmethod
    def of(cls, values: dict | None = None, source: str | None = None):
        """The table's defaults completed by ``values``; ValueError naming ``source`` and the bad key."""
        out = validate_values(cls.TABLE, dict(values or {}), source or cls.SOURCE)
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in out.items()})

    def with_changes(self, changes: dict, source: str | None = None):
        """A new set: these values changed, validated as a whole (self is left as it was)."""
        return self.of({**self.as_dict(), **changes}, source)

    def as_dict(self) -> dict:
        return {f.name: list(v) if isinstance(v, tuple) else v
                for f in fields(self) for v in (getattr(self, f.name),)}


def parameter_set(name: str, table, source: str) -> type:
    """The frozen dataclass of ``table``: one attribute per parameter, typed by its default."""
    bad = [p.name for p in table if not p.name.isidentifier() or keyword.iskeyword(p.name)]
    if bad:
        raise ValueError(f"{name}: parameter names that are not Python attributes: {', '.join(bad)}")
    columns = [(p.name, tuple if isinstance(p.default, list) else type(p.default)) for p in table]
    return make_dataclass(name, columns, bases=(ParameterSet,), frozen=True,
                          namespace={"TABLE": tuple(table), "SOURCE": source})
