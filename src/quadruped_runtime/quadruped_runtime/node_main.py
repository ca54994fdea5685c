"""The `main()` every node executable shares: init, spin, clean shutdown; needs rclpy."""
from __future__ import annotations

import os
import signal
import sys

# DDS stays on this machine unless the user chose otherwise: what env.sh sets, for executables
# started without it (`ros2 run` from a plain `source install/setup.bash`).
LOOPBACK_DEFAULTS = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}


def loopback_defaults(environ) -> dict:
    """The variables of LOOPBACK_DEFAULTS that ``environ`` does not set (an explicit choice, even
    SUBNET for a graph that spans machines, is kept)."""
    return {k: v for k, v in LOOPBACK_DEFAULTS.items() if not environ.get(k)}


class Uninterrupted:
    """``with UNINTERRUPTED:`` a block that SIGINT must not cut in the middle (a message half written to a
    bag: counted but not in the file, or taken from the reorder buffer but not written). The
    KeyboardInterrupt of remember_sigint's handler is raised at the end of the block instead. A plain
    class, not a generator: the recorder enters it for every message."""

    def __init__(self):
        self.depth = 0
        self.pending = False

    def __enter__(self):
        self.depth += 1

    def __exit__(self, kind, value, tb):
        self.depth -= 1
        if self.depth == 0 and self.pending:
            self.pending = False
            if kind is None:
                raise KeyboardInterrupt
        return False


UNINTERRUPTED = Uninterrupted()


def remember_sigint() -> tuple[list, object]:
    """Install a SIGINT handler that records the signal, then raises KeyboardInterrupt as Python's does
    (at the end of an ``UNINTERRUPTED`` block, when it comes inside one).

    SIGINT raises KeyboardInterrupt wherever the main thread is. Inside rclpy's C++ message
    conversion pybind11 turns it into another exception (a RuntimeError: "Unable to convert call
    argument"), possibly before the context is shut down; with the record, whatever is raised after
    the signal is known to be a clean stop. Returns (the record, the previous handler)."""
    interrupted = []

    def on_sigint(signum, frame):
        interrupted.append(signum)
        if UNINTERRUPTED.depth:
            UNINTERRUPTED.pending = True
            return
        raise KeyboardInterrupt

    return interrupted, signal.signal(signal.SIGINT, on_sigint)


def run(factory, name: str, args=None, on_exit=None):
    """Create the node with ``factory()`` and spin it until SIGINT / SIGTERM.

    ``factory()`` may return several nodes (a container: one process, one executor, the nodes
    still talking only over topics). A ValueError from the factory (bad parameter, unknown key
    in a config file) is printed and exits with status 2 before anything runs. ``on_exit(node)``
    runs before each node is destroyed, on every exit path.
    """
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.impl.implementation_singleton import rclpy_implementation as _impl

    RCLError = _impl.RCLError

    from .executor import make_executor, spin_forever
    from .intra_process import for_nodes

    interrupted, _ = remember_sigint()      # before rclpy.init: rclpy chains to it
    os.environ.update(loopback_defaults(os.environ))     # before rclpy.init reads it
    try:
        rclpy.init(args=args)
    except RCLError as e:        # e.g. a params file that is not valid YAML: one line, no traceback
        print(f"{name}: {str(e).splitlines()[0]}", file=sys.stderr)
        sys.exit(2)
    nodes = []
    code = 0
    try:
        made = factory()
        nodes = list(made) if isinstance(made, (list, tuple)) else [made]
        # a node off the lock-step path (the recorder) may batch its wake-ups: see make_executor
        executor = make_executor(batch=max(getattr(n, "batch_period", 0.0) for n in nodes))
        for n in nodes:
            executor.add_node(n)
        intra = for_nodes(executor, nodes)     # a container: its nodes talk in-process
        try:
            spin_forever(executor)
        finally:
            if intra is not None:
                intra.close()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as e:
        if interrupted or not rclpy.ok():
            pass      # a signal stopped the node in the middle of a take or a publish
        elif isinstance(e, (ValueError, FileExistsError)):
            print(f"{name}: {e}", file=sys.stderr)
            code = 2
        else:
            raise
    finally:
        for n in nodes:
            if on_exit is not None:
                on_exit(n)
            n.destroy_node()
        rclpy.try_shutdown()
    if code:
        sys.exit(code)


def default_sim_time(node):
    """Every node of the graph runs on /clock unless use_sim_time was set explicitly."""
    from rclpy.parameter import Parameter

    if "use_sim_time" not in node._parameter_overrides:
        node.set_parameters([Parameter("use_sim_time", value=True)])
