"""The `main()` every node executable shares: init, spin, clean shutdown; needs rclpy."""
from __future__ import annotations

import os
import signal
import sys

# DDS stays on this machine unless the user chose otherwise: what env.sh sets, for executables
# started without it (`ros2 run` from a plain `source install/setup.bash`), the tests and the trials' children.
PROFILE_VARIABLE = "FASTRTPS_DEFAULT_PROFILES_FILE"
RANGE_VARIABLE = "ROS_AUTOMATIC_DISCOVERY_RANGE"
LOOPBACK_PROFILE = "fastdds_loopback.xml"      # share/quadruped_runtime/config: every socket on 127.0.0.1


def loopback_defaults(environ, profile: str | None = None) -> dict:
    """What ``environ`` lacks to keep DDS on this machine. Nothing chosen: the project's Fast DDS profile
    (``profile``, default the installed fastdds_loopback.xml: sockets on 127.0.0.1 only, discovery by unicast
    peers there) with the range SYSTEM_DEFAULT, which leaves discovery to the profile (rmw_fastrtps's own
    LOCALHOST set-up binds its sockets on every interface). An explicit range, even SUBNET for a graph across
    machines, is kept; a profile of one's own, another RMW than Fast DDS, or no installed profile: LOCALHOST."""
    if environ.get(RANGE_VARIABLE):
        return {}
    fast_dds = environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp").startswith("rmw_fastrtps")
    if environ.get(PROFILE_VARIABLE) or not fast_dds:
        return {RANGE_VARIABLE: "LOCALHOST"}
    if profile is None:
        try:
            from .share import config_file
            profile = str(config_file("quadruped_runtime", LOOPBACK_PROFILE))
        except (FileNotFoundError, ImportError):
            return {RANGE_VARIABLE: "LOCALHOST"}
    return {PROFILE_VARIABLE: profile, RANGE_VARIABLE: "SYSTEM_DEFAULT"}


def loopback_env(environ) -> dict:
    """``environ`` with loopback_defaults applied, and LOCALHOST instead of a range that would leave the
    machine (what the tests and a trial's own processes always run with)."""
    env = {**environ, **loopback_defaults(environ)}
    ours = env.get(PROFILE_VARIABLE, "").endswith(LOOPBACK_PROFILE) and env[RANGE_VARIABLE] == "SYSTEM_DEFAULT"
    if env[RANGE_VARIABLE] != "LOCALHOST" and not ours:
        env[RANGE_VARIABLE] = "LOCALHOST"
    return env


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

    def raise_deferred(self):
        """Raise the KeyboardInterrupt of a signal deferred outside any block (in_executor_bookkeeping)."""
        if self.pending and self.depth == 0:
            self.pending = False
            raise KeyboardInterrupt


UNINTERRUPTED = Uninterrupted()
_BOOKKEEPING = ("node.py", "subscription.py", "timer.py", "client.py", "service.py", "waitable.py", "context.py",
                "guard_condition.py", "event_handler.py")


def in_executor_bookkeeping(frame) -> bool:
    """Whether Python code at ``frame`` is rclpy's own entity code called straight from the executor's C++ loop.

    rclpy 7.1.6's EventsExecutor registers a new entity's event callback (reading rclpy properties such as
    ``Subscription.handle`` and ``Node.subscriptions``) and records the entity only after. A KeyboardInterrupt
    between the two (a node's first wait, right after "ready") leaves a callback no shutdown removes, and the
    process aborts at exit ("Destroying callback manager with callbacks remaining": the recorder, CI run 25).
    Anywhere else, a user callback among them, Ctrl-C interrupts at once, as rclpy's does: a callback that went on
    would run against the context rclpy's signal thread is shutting down, and the EventsExecutor crashes (SIGSEGV)
    naming the node of a callback that fails then."""
    executor = sys.modules.get(f"{__package__}.executor")     # not imported: nothing spins yet
    if executor is None:
        return False
    rclpy = os.path.dirname(sys.modules["rclpy"].__file__) + os.sep
    f = frame
    while f is not None and f.f_code.co_filename.startswith(rclpy):
        if os.path.basename(f.f_code.co_filename) not in _BOOKKEEPING:
            return False
        f = f.f_back
    return f is not frame and f is not None and f.f_code is executor.spin_forever.__code__


def remember_sigint() -> tuple[list, object]:
    """Install a SIGINT handler that records the signal, then raises KeyboardInterrupt as Python's does
    (at the end of an ``UNINTERRUPTED`` block, when it comes inside one).

    SIGINT raises KeyboardInterrupt wherever the main thread is. Inside rclpy's C++ message
    conversion pybind11 turns it into another exception (a RuntimeError: "Unable to convert call
    argument"), possibly before the context is shut down; with the record, whatever is raised after
    the signal is known to be a clean stop. One that comes inside rclpy's executor bookkeeping is raised after it
    (in_executor_bookkeeping). Returns (the record, the previous handler)."""
    interrupted = []

    def on_sigint(signum, frame):
        interrupted.append(signum)
        if UNINTERRUPTED.depth or in_executor_bookkeeping(frame):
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
    from .executor import make_executor, spin_forever
    from .intra_process import for_nodes
    from .rclpy_compat import RCLError

    interrupted, _ = remember_sigint()      # before rclpy.init: rclpy chains to it
    os.environ.update(loopback_defaults(os.environ))     # before rclpy.init reads it
    try:
        rclpy.init(args=args)
    except RCLError as e:        # e.g. a params file that is not valid YAML: one line, no traceback
        print(f"{name}: {str(e).splitlines()[0]}", file=sys.stderr)
        sys.exit(2)
    nodes, executor = [], None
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
        try:
            with UNINTERRUPTED:     # a second Ctrl-C waits for the teardown (a bag's finalisation among it)
                _tear_down(rclpy, executor, nodes, on_exit)
        except KeyboardInterrupt:
            pass                  # it came during the teardown: done, the process exits as asked
    if code:
        sys.exit(code)


def _tear_down(rclpy, executor, nodes, on_exit):
    from .rclpy_compat import RCLError

    if executor is not None:
        # the executor lets go of every node before they are destroyed: rclpy's EventsExecutor otherwise
        # still holds their entities' event callbacks, and destroying them then can crash the process
        try:
            executor.shutdown(timeout_sec=5.0)
        except Exception:      # noqa: BLE001 - stopping anyway
            pass
    for n in nodes:
        if on_exit is not None:
            on_exit(n)
        n.destroy_node()
    try:
        rclpy.try_shutdown()
    except RCLError:      # rclpy's signal thread shut the context down at the same moment ("already called")
        pass


def default_sim_time(node):
    """Every node of the graph runs on /clock unless use_sim_time was set explicitly."""
    from rclpy.parameter import Parameter

    from .rclpy_compat import parameter_overrides

    if "use_sim_time" not in parameter_overrides(node):
        node.set_parameters([Parameter("use_sim_time", value=True)])
