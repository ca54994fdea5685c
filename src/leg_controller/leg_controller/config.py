"""Read leg-controller parameters from ROS 2 parameter files, as the nodes would get them.

For the in-process runner and the trial tool: for each leg, the "/**" section then the
``leg_controller_<LEG>`` section of each file in order, later values winning, validated
against the parameter table (errors name the file and the key).
"""
from __future__ import annotations

import yaml

from quadruped_description.model import LEGS

from .params import validate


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


def load(paths, overrides: dict | None = None) -> dict:
    """{leg: validated parameter dict}; ``overrides`` maps 'KEY' (all legs) or 'LEG.KEY' to a value."""
    raw = {leg: {"leg": leg} for leg in LEGS}
    for path in paths:
        sec = _sections(path)
        unknown = set(sec) - {"**"} - {f"leg_controller_{leg}" for leg in LEGS}
        if unknown:
            raise ValueError(f"{path}: unknown section {sorted(unknown)[0]!r} "
                             "(expected '/**' or leg_controller_HL/FL/HR/FR)")
        for leg in LEGS:
            raw[leg].update(sec.get("**", {}))
            raw[leg].update(sec.get(f"leg_controller_{leg}", {}))
    for key, value in (overrides or {}).items():
        legs, k = (LEGS, key) if "." not in key else ((key.split(".", 1)[0],), key.split(".", 1)[1])
        for leg in legs:
            if leg not in raw:
                raise ValueError(f"--set {key}: unknown leg {leg!r}")
            raw[leg][k] = value
    where = ", ".join(paths) or "defaults"
    out = {leg: validate(raw[leg], f"{where} [leg_controller_{leg}]") for leg in LEGS}
    for leg in LEGS:
        if out[leg]["leg"] != leg:
            raise ValueError(f"{where}: section leg_controller_{leg} sets leg = {out[leg]['leg']!r}")
    return out
