"""Helpers shared by all node shells: message types by name, message <-> dict, stamps."""

from __future__ import annotations

import importlib
import math
from typing import Any


def message_class(type_name: str) -> type:
    """Import a ROS message class from ``pkg/msg/Name`` (or ``pkg/Name``)."""
    parts = type_name.replace("::", "/").split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3:
        raise ValueError(f"message type {type_name!r} is not of the form pkg/msg/Name")
    module = importlib.import_module(f"{parts[0]}.{parts[1]}")
    return getattr(module, parts[2])


def message_to_dict(msg: Any) -> Any:
    """Convert a ROS message (recursively) to plain Python values for JSON output."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: message_to_dict(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ in ("array", "ndarray"):
        return [message_to_dict(v) for v in msg]
    if isinstance(msg, float) and not math.isfinite(msg):
        return str(msg)
    if hasattr(msg, "item"):
        return msg.item()
    return msg


def stamp_to_s(stamp: Any) -> float:
    """builtin_interfaces/Time -> seconds (float)."""
    return stamp.sec + stamp.nanosec * 1e-9


def s_to_stamp(t_s: float, stamp: Any) -> Any:
    """Fill a builtin_interfaces/Time from seconds; returns the same object."""
    sec = math.floor(t_s)
    stamp.sec = int(sec)
    stamp.nanosec = int(round((t_s - sec) * 1e9)) % 1_000_000_000
    return stamp


def fill_message(msg: Any, values: Any, stamp_field: str = "stamp_s") -> Any:
    """Copy the fields of a dataclass (or dict) into a ROS message with the same field names.

    ``values.<stamp_field>`` (seconds) goes to ``msg.header.stamp``; tuples become lists; names the
    message does not have are ignored. Returns ``msg``.
    """
    items = values.items() if isinstance(values, dict) else vars(values).items()
    names = msg.get_fields_and_field_types()
    for name, value in items:
        if name == stamp_field and "header" in names:
            s_to_stamp(value, msg.header.stamp)
        elif name in names:
            setattr(msg, name, list(value) if isinstance(value, tuple) else value)
    return msg


def declare_ranged(node: Any, name: str, default: Any, low: float | None, high: float | None, description: str,
                   integer: bool = False) -> Any:
    """Declare a parameter with its range; an out-of-range or wrongly typed override is logged and the
    default used. ``integer``: an INTEGER parameter (a count: ``-p name:=2``) with an integer range.
    ``low``/``high`` None: no range (bools, strings, lists). An integer override of a floating-point
    parameter is taken as that number (``-p envelope_floor_m:=200`` means 200.0: rclpy alone refuses
    it as the wrong type, and the node would silently run on the default)."""
    import rclpy.exceptions
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.parameter import Parameter

    desc = ParameterDescriptor(name=name, description=description)
    ranged = low is not None and high is not None
    if integer:
        default = int(default)
        if ranged:
            desc.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
    elif isinstance(default, float) or (ranged and not isinstance(default, bool)):
        default = float(default)
        if ranged:
            desc.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
    if not getattr(node, "_integers_as_doubles", False):  # once per node: the same rule for a run-time set
        node._integers_as_doubles = True
        node.add_pre_set_parameters_callback(lambda params: [_integer_as_double(node, p) for p in params])
    override = node._parameter_overrides.get(name)  # -p / --params-file values (rclpy keeps them here)
    value = default if override is None else override.value
    if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    try:
        want, got = Parameter.Type.from_parameter_value(default), Parameter.Type.from_parameter_value(value)
        if got != want:  # declared from ``value``, rclpy would take its type as the parameter's
            raise TypeError(f"is of type {got.name}, expected {want.name}")
        return node.declare_parameter(name, value, desc, ignore_override=True).value
    except (rclpy.exceptions.InvalidParameterValueException, TypeError) as exc:
        node.get_logger().error(f"parameter {name}={value!r}: {exc}; using the default {default!r}")
        return node.declare_parameter(name, default, desc, ignore_override=True).value


def _integer_as_double(node: Any, param: Any) -> Any:
    """``param`` as a DOUBLE if it is an INTEGER set of a declared DOUBLE parameter (``200`` means
    200.0; rclpy alone refuses it as "Wrong parameter type, expected '3' got '2'"), else unchanged."""
    from rclpy.parameter import Parameter

    if (param.type_ == Parameter.Type.INTEGER and node.has_parameter(param.name)
            and node.get_parameter(param.name).type_ == Parameter.Type.DOUBLE):
        return Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
    return param


def refuse_runtime_sets(node: Any, names: Any) -> None:
    """Refuse, with the reason (also logged), a run-time set of any parameter in ``names``: the node
    reads them once at start-up, so a set that "succeeded" would silently change nothing."""
    from rcl_interfaces.msg import SetParametersResult

    read_once = frozenset(names)

    def on_set(params: list) -> SetParametersResult:
        own = [p.name for p in params if p.name in read_once]
        if not own:
            return SetParametersResult(successful=True)
        reason = f"{own} are read-only after start-up (restart the {node.get_name()} node to change them)"
        node.get_logger().warning(f"parameter set refused: {reason}")
        return SetParametersResult(successful=False, reason=reason)

    node.add_on_set_parameters_callback(on_set)


def warn_undeclared_overrides(node: Any) -> list[str]:
    """Log a warning for every ``-p`` / parameter-file value the node did not declare (a misspelt
    name would otherwise be ignored without a word, e.g. ``envelope_flor_m``); returns the names."""
    unknown = sorted(n for n in node._parameter_overrides if not node.has_parameter(n))
    if unknown:
        node.get_logger().warning(f"unknown parameter(s) ignored: {', '.join(unknown)}")
    return unknown


def spin_once_or_shutdown(executor: Any, timeout_sec: float) -> None:
    """``executor.spin_once(timeout_sec)``; a signal that shuts the context down mid-call always ends as
    ``ExternalShutdownException``.

    rclpy raises ``RCLError`` ("the given context is not valid") instead when SIGTERM/SIGINT lands between
    its own ``ok()`` check and building the wait set; callers that stop on ExternalShutdownException would
    otherwise exit with a traceback and code 1 on a plain ``docker stop`` / ``kill``.
    """
    import rclpy
    import rclpy.executors

    try:
        executor.spin_once(timeout_sec=timeout_sec)
    except rclpy.executors.ExternalShutdownException:
        raise
    except Exception:
        if executor.context.ok():
            raise
        raise rclpy.executors.ExternalShutdownException() from None


def spin_node(make_node: Any, argv: list[str] | None = None) -> int:
    """Run one node until Ctrl-C / shutdown: init, spin, ``node.on_shutdown()`` if any, clean up.

    The common ``main`` of the node shells; returns the process exit code (0).
    """
    import sys

    import rclpy
    import rclpy.executors

    rclpy.init(args=sys.argv if argv is None else argv)
    node = make_node()
    warn_undeclared_overrides(node)
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while executor.context.ok():  # rclpy.spin, but a signal mid-call always ends as a clean stop
            spin_once_or_shutdown(executor, None)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        if hasattr(node, "on_shutdown"):
            node.on_shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
