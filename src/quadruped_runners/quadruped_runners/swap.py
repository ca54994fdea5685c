"""Swap leg controllers on a live graph, like ros2_control's switch_controller (strict).

Every old controller is deactivated, then every new one configured (if needed) and
activated, as one step; if any new one fails to activate, the new ones already
activated are deactivated again and the old ones re-activated, so the old stay in
charge. In lock-step no sim time passes while the simulator waits for the newcomer,
which takes over from the live state (LegControllerNode.on_activate). Each leg is handed over to its new
controller (the simulator's parameter owner.<LEG>, quadruped_sim.ownership) before it is activated, and back
to the old one on a roll-back: the simulator obeys one publisher per leg.
"""
from __future__ import annotations

import time

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters

from quadruped_runtime.waiting import spin_until


READY_WAIT = 1.0       # s: how long a call waits for the service to look ready before it is sent anyway
RESEND = 5.0           # s: a read (GetState, GetParameters) with no answer by then is sent again
READS = (GetState, GetParameters)


class Switcher:
    SERVICES = {ChangeState: "change_state", GetState: "get_state", GetParameters: "get_parameters",
                SetParameters: "set_parameters"}

    def __init__(self, node, spin, simulator: str = "simulator"):
        """node: an rclpy node to make the service calls from; spin(seconds): spins its executor; simulator:
        the simulator node's name."""
        self.node, self.spin, self.simulator = node, spin, simulator.strip("/")
        self._clients = {}
        self.tried = []          # what the last bring_to's attempts met

    def _call(self, name, srv, request, timeout):
        name = name.strip("/")
        key = (name, srv.__name__)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv, f"/{name}/{self.SERVICES[srv]}")
        cli = self._clients[key]
        end = time.monotonic() + timeout
        # service_is_ready() compares the counts of the service's request readers and response writers in the
        # graph (rmw_fastrtps): a same-named node of an earlier graph still listed makes them differ for a while.
        # After READY_WAIT the request is sent anyway: a server that is there answers it.
        spin_until(self.spin, cli.service_is_ready, min(READY_WAIT, timeout / 2), step=0.02)
        # a request sent before the server's reader matched the client's writer is lost (volatile), and so is an
        # answer sent before the client's reader matched: on a loaded machine a soak's swap waited 30 s for one
        # (CI run 16). Reads are sent again every RESEND s; a transition or a hand-over is sent once.
        while True:
            fut = cli.call_async(request)
            wait = end - time.monotonic()
            if spin_until(self.spin, fut.done, min(wait, RESEND) if srv in READS else wait, step=0.005):
                return fut.result()
            cli.remove_pending_request(fut)
            if srv not in READS or time.monotonic() >= end:
                raise RuntimeError(f"{name}: no answer (is the node running?)" if not cli.service_is_ready()
                                   else f"{name}: the call timed out")

    def state(self, name, timeout=5.0) -> str:
        return self._call(name, GetState, GetState.Request(), timeout).current_state.label

    def transition(self, name, tid, timeout=5.0) -> bool:
        return bool(self._call(name, ChangeState, ChangeState.Request(transition=Transition(id=tid)), timeout).success)

    def leg_of(self, name, timeout=30.0) -> str:
        values = self._call(name, GetParameters, GetParameters.Request(names=["leg"]), timeout).values
        if not values or values[0].type != ParameterType.PARAMETER_STRING:
            raise RuntimeError(f"{name}: no 'leg' parameter (is it a leg controller?)")
        return values[0].string_value

    def hand_over(self, leg, name, timeout=30.0) -> None:
        """The simulator obeys ``name``'s publisher on ``leg`` from its next command (owner.<LEG>)."""
        value = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="/" + name.strip("/"))
        request = SetParameters.Request(parameters=[Parameter(name=f"owner.{leg}", value=value)])
        result = self._call(self.simulator, SetParameters, request, timeout).results[0]
        if not result.successful:
            raise RuntimeError(f"{self.simulator} refused owner.{leg} = {name}: {result.reason}")

    def bring_to(self, name, tid, goal: str, timeout=60.0, attempt=2.0) -> bool:
        """Make the transition ``tid`` unless ``name`` is in state ``goal`` already. A call made just as the nodes
        discover each other can lose its request or its response (the server answers before it has matched the
        client); such a call is made again after ``attempt`` s, the state checked first (get_state is safe to
        repeat), until ``timeout``."""
        end = time.monotonic() + timeout
        self.tried = []
        while time.monotonic() < end:
            left = min(attempt, end - time.monotonic())
            try:
                state = self.state(name, left)
                if state == goal or self.transition(name, tid, left):
                    return True
                self.tried.append(f"refused in state {state}")
            except RuntimeError as e:       # no answer within the attempt: ask again
                self.tried.append(str(e).removeprefix(f"{name}: "))
        return False

    def attempts(self) -> str:
        """What the last ``bring_to``'s attempts met, counted: '3 x no lifecycle service ..., 1 x refused ...'."""
        counts = {}
        for t in self.tried:
            counts[t] = counts.get(t, 0) + 1
        return ", ".join(f"{n} x {t}" for t, n in counts.items()) or "no attempt"

    def switch(self, pairs, timeout=5.0):
        """pairs: [(old node name, new node name)]. Returns (ok, message)."""
        legs = {}
        for old, new in pairs:
            if self.state(old, timeout) != "active":
                return False, f"{old} is not active: nothing to swap out"
            if self.state(new, timeout) not in ("unconfigured", "inactive"):
                return False, f"{new} is {self.state(new, timeout)}, expected unconfigured or inactive"
            # a parameter service seen for the first time: on a slow machine discovery takes a while (30 s)
            legs[old], new_leg = self.leg_of(old, max(timeout, 30.0)), self.leg_of(new, max(timeout, 30.0))
            if new_leg != legs[old]:
                return False, f"{old} drives {legs[old]}, {new} drives {new_leg}: not the same leg"
        for old, _ in pairs:
            self.transition(old, Transition.TRANSITION_DEACTIVATE, timeout)
        activated = []
        for old, new in pairs:
            if self.state(new, timeout) == "unconfigured" and not self.transition(
                    new, Transition.TRANSITION_CONFIGURE, timeout):
                return self._roll_back(pairs, activated, timeout, f"{new} failed to configure")
            self.hand_over(legs[old], new, max(timeout, 30.0))
            if not self.transition(new, Transition.TRANSITION_ACTIVATE, timeout):
                return self._roll_back(pairs, activated, timeout, f"{new} failed to activate")
            activated.append(new)
        return True, "switched " + ", ".join(f"{o} -> {n}" for o, n in pairs)

    def _roll_back(self, pairs, activated, timeout, why):
        for new in activated:
            self.transition(new, Transition.TRANSITION_DEACTIVATE, timeout)
        for old, _ in pairs:
            self.hand_over(self.leg_of(old, max(timeout, 30.0)), old, max(timeout, 30.0))
            self.transition(old, Transition.TRANSITION_ACTIVATE, timeout)
        return False, why + "; the old controllers stay in charge"
