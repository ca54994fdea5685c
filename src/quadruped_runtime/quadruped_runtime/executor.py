"""The executors the project's nodes spin on (needs rclpy): ``make_executor`` gives rclpy's C++
EventsExecutor (the default), this module's LeanExecutor (``QUADRUPED_EXECUTOR=lean``) or rclpy's
SingleThreadedExecutor (``=stock``); ``spin_forever`` spins any of them (docs/benchmark.md).

LeanExecutor, a leaner single-threaded executor for the lock-step graph:

rclpy 7.1.6's SingleThreadedExecutor runs one callback per wait: for every message it
rebuilds the wait set from every entity of every node (through an ExitStack), wraps the
callback in a Task coroutine and triggers its own guard condition twice, which wakes the
next wait at once. Profiled on the composed lock-step graph, that machinery was the largest
cost (docs/benchmark.md). This executor keeps rclpy's semantics for one thread and does
the same work with less: one wait, then every entity that wait found ready is taken and
its callback called directly, in the order timers, subscriptions, services, clients,
guard conditions, waitables (QoS events). Coroutine callbacks (``async def``) are handed
to rclpy's Task machinery as usual, and so are futures' done-callbacks.

It is a drop-in for SingleThreadedExecutor (``spin``, ``spin_once``,
``spin_until_future_complete``, ``add_node``); callback groups are not consulted, since
one thread never runs two callbacks at once. ``QUADRUPED_EXECUTOR=stock`` makes every
project node use rclpy's SingleThreadedExecutor instead.
"""
from __future__ import annotations

import inspect
import os
import time

from rclpy.exceptions import InvalidHandle
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor, TimeoutObject
from rclpy.utilities import timeout_sec_to_nsec
from rclpy.waitable import NumberOfEntities

from .rclpy_compat import bind, events_executor, executor_tasks, futures_of, message_only, own_guards, wait_set


async def _await(coroutine):
    return await coroutine


class LeanExecutor(Executor):
    """Single-threaded: every callback made ready by one wait runs before the next wait."""

    def __init__(self, *, context=None, batch: float = 0.0):
        super().__init__(context=context)
        self._key = None
        self._batch = batch

    def spin_once(self, timeout_sec: float | None = None) -> None:
        self._spin_once(timeout_sec, lambda: False)

    def spin_once_until_future_complete(self, future, timeout_sec=None) -> None:
        future.add_done_callback(lambda _: self.wake())
        self._spin_once(timeout_sec, future.done)

    def _later(self, result):
        """A callback returned a coroutine: let rclpy's Task machinery drive it."""
        if inspect.iscoroutine(result):
            self.create_task(_await, result)

    def _run_tasks(self):
        with executor_tasks(self) as pending:
            tasks = list(pending)
        if not tasks:
            return
        for task, _, _ in tasks:
            if not task.executing() and not task.done():
                task()
                if task.exception() is not None:
                    raise task.exception()
        with executor_tasks(self) as pending:
            pending[:] = [t for t in pending if not t[0].done() and not t[0].cancelled()]

    def _entities(self):
        """The entities of every node, and a wait set sized for them; rebuilt only when they change."""
        subs, timers, clients, services, guards, waitables = [], [], [], [], [], []
        for node in self.get_nodes():
            subs.extend(node.subscriptions)
            timers.extend(node.timers)
            clients.extend(node.clients)
            services.extend(node.services)
            guards.extend(node.guards)
            waitables.extend(node.waitables)
        own = own_guards(self)
        lists = (subs, timers, clients, services, guards, waitables)
        # the cache holds the entities, so an id in the key cannot be reused by a new one
        key = tuple(tuple(map(id, lst)) for lst in lists)
        if key == self._key:
            return
        count = NumberOfEntities(len(subs), len(guards) + len(own), len(timers), len(clients), len(services))
        for w in waitables:
            count += w.get_num_entities()
        ws = wait_set(count, self._context)
        self._wait_set, self._waitables = ws, waitables
        handles = [e.handle for e in subs + timers + clients + services + guards + own] + waitables + [self._context.handle]
        self._enters = [h.__enter__ for h in handles]
        self._exits = [h.__exit__ for h in reversed(handles)]
        self._adds = ([(ws.add_subscription, e.handle) for e in subs] + [(ws.add_client, e.handle) for e in clients]
                      + [(ws.add_service, e.handle) for e in services] + [(ws.add_timer, e.handle) for e in timers]
                      + [(ws.add_guard_condition, e.handle) for e in guards + own])
        # ready entity (by pointer) -> what to do with it, in rclpy's order
        self._calls = {kind: {e.handle.pointer: (fn, e) for e in lst} for kind, lst, fn in (
            ("timer", timers, self._call_timer), ("subscription", subs, self._call_subscription),
            ("service", services, self._call_service), ("client", clients, self._call_client),
            ("guard_condition", [g for g in guards if getattr(g, "callback", None) is not None], self._call_guard))}
        self._key = key

    def _spin_once(self, timeout_sec, condition) -> None:
        if self._is_shutdown or condition():
            return
        self._run_tasks()
        self._entities()
        ready = []
        held = 0    # every handle is held for the wait: a destroy from another thread waits for it
        try:
            try:
                for enter in self._enters:
                    enter()
                    held += 1
            except InvalidHandle:
                self._key = None     # destroyed meanwhile: rebuild on the next spin
                return
            wait_set = self._wait_set
            wait_set.clear_entities()
            for add, h in self._adds:
                add(h)
            for w in self._waitables:
                w.add_to_wait_set(wait_set)
            if isinstance(timeout_sec, TimeoutObject):   # from spin_until_future_complete
                timeout_sec = timeout_sec.timeout
            wait_set.wait(timeout_sec_to_nsec(timeout_sec))
            if self._is_shutdown:
                return
            if not self._context.ok():
                raise ExternalShutdownException()
            for kind, calls in self._calls.items():
                if calls:
                    ready += [calls[p] for p in wait_set.get_ready_entities(kind) if p in calls]
            ready_waitables = [(w, w.take_data()) for w in self._waitables if w.is_ready(wait_set)]
        finally:
            for leave in self._exits[len(self._exits) - held:]:
                leave(None, None, None)
        for fn, entity in ready:
            fn(entity)
        for w, data in ready_waitables:
            for future in futures_of(w):
                bind(future, self)
            self._later(w.execute(data))
        self._run_tasks()
        if self._batch > 0:
            time.sleep(self._batch)   # let messages collect: the next wait drains every ready subscription

    # the same calls rclpy's Executor._take_* make, without the Task around them
    @staticmethod
    def _take(entity, take, *args):
        """``take(*args)`` with the entity's handle held; None if the entity is gone."""
        try:
            with entity.handle:
                return take(*args)
        except InvalidHandle:
            return None

    def _call_timer(self, t):
        try:
            with t.handle:
                if not t.handle.is_timer_ready():
                    return
                t.handle.call_timer()
        except InvalidHandle:
            return
        self._later(t.callback())

    def _call_guard(self, g):
        self._later(g.callback())

    def _call_subscription(self, s):
        while True:
            info = self._take(s, s.handle.take_message, s.msg_type, s.raw)
            if info is None:
                return
            if message_only(s):
                self._later(s.callback(info[0]))
            else:
                self._later(s.callback(*info))
            if self._batch <= 0:
                return     # one message per ready subscription per wait, as rclpy does

    def _call_service(self, s):
        request, header = self._take(s, s.handle.service_take_request, s.srv_type.Request) or (None, None)
        if header is None:
            return
        response = s.callback(request, s.srv_type.Response())
        if inspect.iscoroutine(response):
            async def reply(coroutine=response):
                s.send_response(await coroutine, header)
            self.create_task(reply)
        else:
            s.send_response(response, header)

    def _call_client(self, c):
        header, response = self._take(c, c.handle.take_response, c.srv_type.Response) or (None, None)
        if header is None:
            return
        try:
            future = c.get_pending_request(header.request_id.sequence_number)
        except KeyError:
            return   # the request was cancelled
        bind(future, self)
        future.set_result(response)


def make_executor(context=None, batch: float = 0.0) -> Executor:
    """The executor every project node spins on: rclpy's EventsExecutor (C++), or with
    ``QUADRUPED_EXECUTOR=lean`` this module's LeanExecutor, ``=stock`` rclpy's SingleThreadedExecutor.

    ``batch`` > 0 (wall seconds, LeanExecutor only), for nodes off the lock-step path (the recorder,
    monitors): after handling what one wait found, sleep that long, then take every message a ready
    subscription holds. Far fewer wake-ups for the same messages; each message waits up to ``batch`` longer.
    """
    kind = os.environ.get("QUADRUPED_EXECUTOR", "events")
    if kind == "events":
        import rclpy
        return events_executor(context if context is not None else rclpy.get_default_context())
    if kind == "stock":
        return SingleThreadedExecutor(context=context)
    if kind != "lean":
        raise ValueError(f"QUADRUPED_EXECUTOR={kind!r}: expected 'events', 'lean' or 'stock'")
    return LeanExecutor(context=context, batch=batch)


def spin_forever(executor) -> None:
    """``executor.spin()``, through ``spin_once`` with a bounded wait.

    rclpy 7.1.6's EventsExecutor never fires a timer inside ``spin()`` or ``spin_once()`` without a
    timeout (its event queue waits with no deadline and the timers' due times are not consulted:
    measured, 0 of 40 ticks of a 50 ms steady timer in 10 s), while ``spin_once(timeout_sec)`` fires
    them on time. That is what stopped a process-per-node graph on it: the simulator's re-publish
    timer never ran, so a controller started after the first state never got one to answer.

    A Ctrl-C that came while the EventsExecutor read rclpy's own entities (``node_main.in_executor_bookkeeping``)
    comes out here, after that ``spin_once``."""
    from .node_main import UNINTERRUPTED

    while executor.context.ok():
        try:
            executor.spin_once(timeout_sec=1.0)
            UNINTERRUPTED.raise_deferred()
        except ExternalShutdownException:
            return           # the context was shut down (rclpy.shutdown, a signal): as spin() ends
