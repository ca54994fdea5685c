"""Every place the project reaches past rclpy's public API, in one module (needs rclpy).

Written for rclpy 7.1.6 (ROS 2 Jazzy, the PyPI wheels). Each workaround below says what rclpy lacks and what
would replace it; ``test_rclpy_compat.py`` checks that each still works and fails once rclpy offers the public
way (so the workaround can go). At import, ``differences()`` names what differs on another rclpy and a warning
says so: nothing is patched, every other module of the project goes through these functions.

=============================  ====================================================  ================================
what                           why (rclpy 7.1.6)                                      public replacement
=============================  ====================================================  ================================
``parameter_overrides(node)``  a node's overrides (``--params-file``, ``-p``) are      none in rclpy; ``node.
``declared(node)``             only in ``Node._parameter_overrides``; the declared    _parameter_overrides`` /
                               names in ``Node._parameters``                          ``_parameters``
``message_only(sub)``          whether a subscription's callback takes a MessageInfo  ``Subscription.CallbackType``
                               (``Subscription._callback_type``)                      is public, the attribute not
``wait_set(...)``,             the C extension's WaitSet and EventsExecutor (the      ``rclpy.experimental.
``events_executor(context)``   LeanExecutor's own wait; the Events executor without   EventsExecutor`` (it enables
                               enabling faulthandler under pytest's capture)          faulthandler unconditionally)
``executor_tasks(ex)``,        LeanExecutor runs rclpy's Tasks and wakes on the        rclpy's Executor internals
``own_guards(ex)``,            executor's own guard conditions; a future handed to a
``bind(future, ex)``,          callback needs its executor (``Future._set_executor``)
``futures_of(waitable)``
``release(node)``              ``Node.destroy_node`` leaves a LifecycleNode's state    none in rclpy 7.1.6: a
                               machine (``LifecycleNode._state_machine``), which       LifecycleNode has no
                               holds a share of the node handle, so the destroyed      destroy_node of its own
                               node stays in the graph (matched by every writer) until
                               the garbage collector frees it, or the process exits
``Rcl``                        the publisher GID of a received message: MessageInfo    ``publisher_gid`` in MessageInfo
                               has none (ros2/rclpy#1466, Kilted's 9.x); rcl's         (rclpy >= 9)
                               ``rcl_take_serialized_message`` through ctypes on the
                               libraries rclpy has loaded (``/proc/self/maps``)
=============================  ====================================================  ================================
"""
from __future__ import annotations

import ctypes
import faulthandler
import re
import warnings
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from rclpy.impl.implementation_singleton import rclpy_implementation as _impl
from rclpy.node import Node
from rclpy.subscription import Subscription

WRITTEN_FOR = "7.1.6"
RCLError = _impl.RCLError


def rclpy_version() -> str:
    """The installed rclpy's version: the wheel's metadata, else its package.xml (a stock install)."""
    try:
        return version("ros-jazzy-rclpy")
    except PackageNotFoundError:
        from ament_index_python import get_package_share_directory
        text = (Path(get_package_share_directory("rclpy")) / "package.xml").read_text()
        return re.search(r"<version>([^<]+)</version>", text).group(1)


def differences() -> list[str]:
    """What differs, on the rclpy installed, from what these workarounds were written for (empty: nothing)."""
    out = []
    v = rclpy_version()
    if v != WRITTEN_FOR:
        out.append(f"rclpy {v} (the workarounds in quadruped_runtime/rclpy_compat.py were written for {WRITTEN_FOR})")
    for owner, name in ((_impl, "WaitSet"), (_impl, "EventsExecutor"), (_impl, "Subscription"),
                        (Subscription, "CallbackType")):
        if not hasattr(owner, name):
            out.append(f"rclpy has no {getattr(owner, '__name__', owner)}.{name}")
    from rclpy.executors import Executor
    for name in ("_guard", "_sigint_gc", "_tasks", "_tasks_lock"):
        if name not in Executor.__init__.__code__.co_names:
            out.append(f"rclpy's Executor no longer sets {name} (LeanExecutor uses it)")
    for name in ("_parameter_overrides", "_parameters"):
        if name not in Node.__init__.__code__.co_names:
            out.append(f"rclpy's Node no longer sets {name} (parameter_overrides / declared use it)")
    return out      # (whether a message info carries publisher_gid needs a message: test_rclpy_compat.py)


# ------------------------------------------------------------------ nodes and subscriptions
def parameter_overrides(node) -> dict:
    """name -> Parameter given to ``node`` at start-up (parameter files, ``-p``)."""
    return node._parameter_overrides


def declared(node) -> set:
    """The names of the parameters declared on ``node``."""
    return set(node._parameters)


def release(node) -> None:
    """After a LifecycleNode's ``destroy_node``: destroy its state machine once nothing uses it, so that the node
    leaves the graph now.

    Measured on rclpy 7.1.6: a LifecycleNode destroyed and its context shut down was still listed by `ros2 node
    list`, its subscriptions still matched by the graph's writers, until the garbage collector broke the reference
    cycles (in a test session, for as long as a test file). A SenderSubscription's own rcl subscription holds its
    node the same way (the simulator, a recorder with ``publishers``), but destroying that handle early can abort
    the process (quadruped_runtime.senders), so it is left to the collector: those nodes stay listed until then."""
    machine = getattr(node, "_state_machine", None)
    if machine is not None:
        machine.destroy_when_not_in_use()


def message_only(sub) -> bool:
    """Whether ``sub``'s callback takes the message alone (no MessageInfo)."""
    return sub._callback_type is Subscription.CallbackType.MessageOnly


def subscription_handle(node, msg_type, topic: str, qos_profile):
    """A bare rcl subscription of ``node`` (a Waitable's own: quadruped_runtime.senders)."""
    with node.handle:
        return _impl.Subscription(node.handle, msg_type, topic, qos_profile.get_c_qos_profile())


# ------------------------------------------------------------------ executors
def wait_set(count, context):
    """A C wait set sized for ``count`` (rclpy.waitable.NumberOfEntities) in ``context``."""
    return _impl.WaitSet(count.num_subscriptions, count.num_guard_conditions, count.num_timers,
                         count.num_clients, count.num_services, count.num_events, context.handle)


def events_executor(context):
    """rclpy.experimental.EventsExecutor as it makes itself, except that Python's faulthandler is enabled only
    where stderr is a real file (under pytest's capture ``faulthandler.enable()`` raises)."""
    try:
        faulthandler.enable()
    except (AttributeError, ValueError, OSError):    # io.UnsupportedOperation is an OSError and a ValueError
        pass
    ex = _impl.EventsExecutor(context)
    context.on_shutdown(ex.wake)
    return ex


class executor_tasks:
    """``with executor_tasks(ex) as tasks:`` rclpy's pending Tasks of ``ex`` (a list of (task, entity, node));
    ``tasks[:] = ...`` replaces them, under the executor's lock."""

    def __init__(self, executor):
        self.executor = executor

    def __enter__(self):
        self.executor._tasks_lock.__enter__()
        return self.executor._tasks

    def __exit__(self, *exc):
        return self.executor._tasks_lock.__exit__(*exc)


def own_guards(executor) -> list:
    """The guard conditions an rclpy Executor wakes itself with (``wake()``, SIGINT)."""
    return [executor._guard, executor._sigint_gc]


def bind(future, executor) -> None:
    """Tell ``future`` which executor runs its done-callbacks."""
    future._set_executor(executor)


def futures_of(waitable) -> list:
    return waitable._futures


# ------------------------------------------------------------------ rcl through ctypes
GID_SIZE = 16          # RMW_GID_STORAGE_SIZE since Iron (rmw/types.h)
RCL_RET_OK, RCL_RET_SUBSCRIPTION_TAKE_FAILED = 0, 401


class Allocator(ctypes.Structure):            # rcutils_allocator_t
    _fields_ = [("allocate", ctypes.c_void_p), ("deallocate", ctypes.c_void_p), ("reallocate", ctypes.c_void_p),
                ("zero_allocate", ctypes.c_void_p), ("state", ctypes.c_void_p)]


class Bytes(ctypes.Structure):                # rcutils_uint8_array_t = rmw_serialized_message_t
    _fields_ = [("buffer", ctypes.c_void_p), ("buffer_length", ctypes.c_size_t),
                ("buffer_capacity", ctypes.c_size_t), ("allocator", Allocator)]


class Gid(ctypes.Structure):                  # rmw_gid_t
    _fields_ = [("implementation_identifier", ctypes.c_char_p), ("data", ctypes.c_uint8 * GID_SIZE)]


class MessageInfo(ctypes.Structure):          # rmw_message_info_t (Jazzy)
    _fields_ = [("source_timestamp", ctypes.c_int64), ("received_timestamp", ctypes.c_int64),
                ("publication_sequence_number", ctypes.c_uint64), ("reception_sequence_number", ctypes.c_uint64),
                ("publisher_gid", Gid), ("from_intra_process", ctypes.c_bool)]


def _loaded(name: str):
    """A shared library rclpy has loaded, by file name (the wheels' or /opt/ros/jazzy/lib's)."""
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            if path.endswith("/" + name):
                return ctypes.CDLL(path)
    raise OSError(f"{name} is not loaded: is rclpy imported and initialised?")


class Rcl:
    """The rcl / rcutils / rmw calls a serialized take with its sender needs, bound once per process."""
    _lib = None

    @classmethod
    def get(cls) -> "Rcl":
        if cls._lib is None:
            cls._lib = cls()
        return cls._lib

    def __init__(self):
        rcl, rcutils = _loaded("librcl.so"), _loaded("librcutils.so")
        rcutils.rcutils_get_default_allocator.restype = Allocator
        self.allocator = rcutils.rcutils_get_default_allocator()
        self.array_init = rcutils.rcutils_uint8_array_init
        self.array_init.argtypes = [ctypes.POINTER(Bytes), ctypes.c_size_t, ctypes.POINTER(Allocator)]
        self.array_fini = rcutils.rcutils_uint8_array_fini
        self.array_fini.argtypes = [ctypes.POINTER(Bytes)]
        self.take = rcl.rcl_take_serialized_message
        self.take.argtypes = [ctypes.c_void_p, ctypes.POINTER(Bytes), ctypes.POINTER(MessageInfo), ctypes.c_void_p]
        self.rmw_publisher = rcl.rcl_publisher_get_rmw_handle
        self.rmw_publisher.restype, self.rmw_publisher.argtypes = ctypes.c_void_p, [ctypes.c_void_p]
        self._gid_for_publisher = None

    def gid_for_publisher(self, rmw_publisher: int) -> bytes:
        if self._gid_for_publisher is None:          # in the rmw implementation rcl was built with
            with open("/proc/self/maps") as maps:
                paths = {line.split()[-1] for line in maps if "/librmw_" in line}
            for path in sorted(paths):
                f = getattr(ctypes.CDLL(path), "rmw_get_gid_for_publisher", None)
                if f is not None and not path.endswith("/librmw.so"):
                    f.argtypes = [ctypes.c_void_p, ctypes.POINTER(Gid)]
                    self._gid_for_publisher = f
                    break
            else:
                raise OSError("no loaded rmw implementation has rmw_get_gid_for_publisher")
        gid = Gid()
        if self._gid_for_publisher(rmw_publisher, ctypes.byref(gid)) != RCL_RET_OK:
            raise RuntimeError("rmw_get_gid_for_publisher failed")
        return bytes(gid.data)


def publisher_gid(publisher) -> bytes:
    """The GID of an rclpy Publisher, as a subscription's message info and the graph give it."""
    lib = Rcl.get()
    with publisher.handle:
        return lib.gid_for_publisher(lib.rmw_publisher(publisher.handle.pointer))


_DIFFERENCES = differences()
if _DIFFERENCES:
    warnings.warn("quadruped_runtime.rclpy_compat: " + "; ".join(_DIFFERENCES), RuntimeWarning, stacklevel=2)
