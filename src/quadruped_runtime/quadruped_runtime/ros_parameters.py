"""Declare a parameter table (quadruped_runtime.parameters) on an rclpy node.

Every parameter gets its description and range in its descriptor; set requests are
checked against the table and refused with the reason; an override that names no
declared parameter (a typo in a config file) stops the node at start-up, naming the
file and the key.
"""
from __future__ import annotations

import sys

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from .rclpy_compat import declared, parameter_overrides


def _params_files() -> list[str]:
    """--params-file arguments of this process (rclpy keeps no copy of the context's arguments)."""
    args = sys.argv
    return [args[i + 1] for i, a in enumerate(args[:-1]) if a == "--params-file"]


def _where(node, name: str) -> str:
    """' (from FILE)' when the value of ``name`` came from a parameter file of this process."""
    if name not in parameter_overrides(node):
        return ""
    files = _params_files()
    return f" (from {' or '.join(files)})" if files else " (from the command line)"


def declare(node, table, apply=None) -> dict:
    """Declare ``table`` on ``node``; returns the validated start-up values.

    A run-time change is validated once and applied by ``apply(changes)`` (name -> value) inside
    the set request: it raises ValueError to refuse the whole request, with the reason, and then
    nothing changes. Without ``apply`` the table checks each value. Read-only parameters are
    refused by their descriptors before that, atomically (rclpy). No exception from a set
    request ever reaches the executor: whatever is raised becomes a refusal naming it.
    """
    values = {}
    for p in table:
        desc = ParameterDescriptor(description=p.description, read_only=p.read_only, dynamic_typing=True)
        whole = isinstance(p.default, int) and not isinstance(p.default, bool)
        if whole and p.lo is not None and p.hi is not None:
            desc.integer_range = [IntegerRange(from_value=int(p.lo), to_value=int(p.hi), step=1)]
        elif p.lo is not None and p.hi is not None and p.length is None and p.choices is None:
            desc.floating_point_range = [FloatingPointRange(from_value=float(p.lo), to_value=float(p.hi))]
        if p.choices is not None:
            desc.additional_constraints = "one of: " + ", ".join(map(str, p.choices))
        where = _where(node, p.name)
        try:
            value = node.declare_parameter(p.name, p.default, desc).value
        except (InvalidParameterValueException, InvalidParameterTypeException) as e:
            # an override outside the descriptor's range (a file's `c: -1.0`): the table says why
            overrides = parameter_overrides(node)
            value = overrides[p.name].value if p.name in overrides else None
            try:
                p.check(value)
            except ValueError as why:
                raise ValueError(f"{node.get_name()}: {why}{where}") from None
            raise ValueError(f"{node.get_name()}: {p.name}: {e}{where}") from None
        try:
            values[p.name] = p.check(value)
        except ValueError as e:
            raise ValueError(f"{node.get_name()}: {e}{where}") from None
    unknown = sorted(set(parameter_overrides(node)) - declared(node))
    if unknown:
        files = _params_files()
        where = f" in {' or '.join(files)}" if files else ""
        raise ValueError(f"{node.get_name()}: unknown parameter {unknown[0]!r}{where} "
                         f"(known: {', '.join(p.name for p in table)})")
    by_name = {p.name: p for p in table}

    def on_set(params):
        changes = {q.name: q.value for q in params if q.name in by_name}
        try:
            if apply is not None:
                apply(changes)
            else:
                for name, value in changes.items():
                    by_name[name].check(value)
        except ValueError as e:
            reason = str(e)
        except Exception as e:     # a bug must not kill the node: refuse, and say what broke
            reason = f"{type(e).__name__}: {e}"
            node.get_logger().error(f"refused a parameter change that raised {reason}")
        else:
            return SetParametersResult(successful=True)
        node.get_logger().warning(f"refused: {reason}")
        return SetParametersResult(successful=False, reason=reason)

    node.add_on_set_parameters_callback(on_set)
    return values
