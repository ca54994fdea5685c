"""The `main()` every node executable shares: init, spin, clean shutdown; needs rclpy."""
from __future__ import annotations

import signal
import sys


def run(factory, name: str, args=None, on_exit=None):
    """Create the node with ``factory()`` and spin it until SIGINT / SIGTERM.

    A ValueError from the factory (bad parameter, unknown key in a config file) is printed
    and exits with status 2 before anything runs. ``on_exit(node)`` runs before the node is
    destroyed, on every exit path.
    """
    import rclpy
    from rclpy.executors import ExternalShutdownException

    from .executor import make_executor

    # SIGINT raises KeyboardInterrupt wherever the main thread is. Inside rclpy's C++ message
    # conversion pybind11 turns it into another exception (a RuntimeError: "Unable to convert
    # call argument"), possibly before the context is shut down. Remember the signal: whatever
    # is raised after it is a clean stop. (Installed before rclpy.init: rclpy chains to it.)
    interrupted = []

    def on_sigint(signum, frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, on_sigint)
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = factory()
        # a node off the lock-step path (the recorder) may batch its wake-ups: see make_executor
        rclpy.spin(node, make_executor(batch=getattr(node, "batch_period", 0.0)))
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
        if node is not None:
            if on_exit is not None:
                on_exit(node)
            node.destroy_node()
        rclpy.try_shutdown()
    if code:
        sys.exit(code)


def default_sim_time(node):
    """Every node of the graph runs on /clock unless use_sim_time was set explicitly."""
    from rclpy.parameter import Parameter

    if "use_sim_time" not in node._parameter_overrides:
        node.set_parameters([Parameter("use_sim_time", value=True)])
