"""Read a leg controller's parameters from ROS 2 parameter files, as its nodes would get them (no rclpy).

For a trial's specification: for each leg, the "/**" section then the ``<PREFIX>_<LEG>`` section of each
file in order, later values winning, validated against the controller's parameter table (errors name the
file and the key).
"""
from __future__ import annotations

import yaml

from quadruped_description.model import LEGS


def _sections(path: str) -> dict:
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{path}: malformed YAML: {e}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: expected a mapping of node names to 'ros__parameters'")
    out = {}
    for node, body in doc.items():
        if not isinstance(body, dict) or set(body) != {"ros__parameters"} or not isinstance(body["ros__parameters"], dict):
            raise ValueError(f"{path}: section {node!r} must hold exactly one 'ros__parameters' mapping")
        out[str(node).lstrip("/")] = body["ros__parameters"]
    return out


def load(paths, validate, prefix: str, overrides: dict | None = None, others=(), skip=frozenset(),
         legs=LEGS) -> dict:
    """{leg: validated parameter dict}; ``overrides`` maps 'KEY' (all legs) or 'LEG.KEY' to a value.

    ``validate`` is the controller's table's, ``prefix`` its node names' (quadruped_runtime.controllers);
    sections of the ``others`` prefixes are left to them, and ``skip`` names '/**' keys that belong to another
    controller's table (as a ROS node ignores what it does not declare).
    """
    raw = {leg: {"leg": leg} for leg in legs}
    known = {"**"} | {f"{p}_{leg}" for p in (prefix, *others) for leg in LEGS}
    for path in paths:
        sec = _sections(path)
        unknown = set(sec) - known
        if unknown:
            raise ValueError(f"{path}: unknown section {sorted(unknown)[0]!r} "
                             f"(expected '/**' or {prefix}_HL/FL/HR/FR)")
        for leg in legs:
            raw[leg].update({k: v for k, v in sec.get("**", {}).items() if k not in skip})
            raw[leg].update(sec.get(f"{prefix}_{leg}", {}))
    for key, value in (overrides or {}).items():
        targets, k = (legs, key) if "." not in key else ((key.split(".", 1)[0],), key.split(".", 1)[1])
        for leg in targets:
            if leg not in LEGS:
                raise ValueError(f"--set {key}: unknown leg {leg!r}")
            if leg in raw:
                raw[leg][k] = value
    where = ", ".join(paths) or "defaults"
    out = {leg: validate(raw[leg], f"{where} [{prefix}_{leg}]") for leg in legs}
    for leg in legs:
        if out[leg]["leg"] != leg:
            raise ValueError(f"{where}: section {prefix}_{leg} sets leg = {out[leg]['leg']!r}")
    return out
