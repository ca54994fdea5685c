"""In-process trial runner: the simulator core and four leg-controller cores, no DDS (a TrialSpec's runner
for sweeps and experiments).

It calls exactly what the nodes call, in the same order, with the same numbers (the
lock-step graph carries float64 values unchanged), and follows the same lock-step protocol
(quadruped_runtime.lockstep: each leg's Answerer gives its dt and waits for the previous
period's modulation; the Stepper lets the world advance), so it reproduces a lock-step graph
trial bit for bit (test_graph.py::test_inprocess_runner_matches_the_lockstep_graph). Used by the experiments, for speed.
"""
from __future__ import annotations

import collections

from coordination.ascending import FORELEGS, AscendingCoordination
from coordination.params import core_arguments
from perturbation.push import LateralPush
from quadruped_description.timebase import nanoseconds, seconds
from quadruped_description import frames
from quadruped_description.model import LEGS
from quadruped_runtime.lockstep import DEFAULT_STEP_LIMIT, Action, Answerer, Stepper
from quadruped_description.orientation import roll_pitch_yaw
from quadruped_sim.world import World
from quadruped_analysis.gait_metrics import fallen
from quadruped_analysis.series import Series, leg_power
from quadruped_runners.spec import TrialSpec
from quadruped_runtime.controllers import make_core


def simulate(spec: TrialSpec, stop_on_fall=True) -> Series:
    """Run the trial ``spec`` describes (its legs, world, push, freeze and coordination; refused: what a
    lock-step in-process run cannot honour). Beside the world's keys it honours:

    sim.mode free with sim.actuation_delay d: the free-running simulator's delay with every command on time
    (quadruped_sim.timing: a command acts d control periods after the state it answers; a leg's first
    command acts at once); lock-step (the default) is d = 0.

    freeze (leg, start, duration, step_limit): that leg's controller stops answering meanwhile, as a frozen
    process would; the simulator then gives its leg sim.lost_leg ('stand': the App. D posture, 'hold': the
    last command), and the controller resumes with the Answerer's step limit (or none). Lock-step's wait
    before declaring it lost takes no sim time, so the freeze starts at once.

    The Series carries when the push began (push_applied_at) and when the freeze held (frozen).
    """
    spec.refuse_for("inprocess")
    leg_params, duration = spec.legs, spec.duration
    sim = spec.sim_values()
    actuation_delay = round(sim["actuation_delay"]) if sim["mode"] == "free" else 0
    lost_leg, freeze = sim["lost_leg"], spec.freeze
    max_step_ns = DEFAULT_STEP_LIMIT if freeze is None or freeze["step_limit"] else None
    push = LateralPush(**spec.push) if spec.push else None
    coordination = AscendingCoordination(**core_arguments(spec.coordination_values())) if spec.coordination else None
    world = World(spec.world_config())
    try:
        ctrls = [make_core(leg_params[leg]) for leg in LEGS]
        h_ns = nanoseconds(world.config.control_period)
        n = round(duration / world.config.control_period)
        stepper = Stepper(LEGS, LEGS)
        sent = [collections.deque(maxlen=actuation_delay + 1) for _ in LEGS]   # the last d + 1 commands
        answerers = [Answerer(h_ns, coordination is not None and leg in FORELEGS, max_step_ns) for leg in LEGS]
        frozen = (LEGS.index(freeze["leg"]), nanoseconds(freeze["start"]),
                  nanoseconds(freeze["start"] + freeze["duration"])) if freeze else None
        series = Series(frozen=(freeze["leg"], freeze["start"], freeze["start"] + freeze["duration"]) if freeze
                        else None)
        mods = {leg: (0.0, 0.0) for leg in LEGS}
        state = world.state()
        outs_last = None
        for k in range(n + 1):
            now = state.time_ns
            outs = []
            for i, (leg, c, answerer) in enumerate(zip(LEGS, ctrls, answerers)):
                if frozen is not None and i == frozen[0] and frozen[1] <= now < frozen[2]:
                    if now == frozen[1] and lost_leg == "stand":
                        world.stand(i)
                    outs.append(outs_last[i])
                    stepper.lose([leg])                  # the simulator steps on without it
                    continue
                outs.append(_answer(i, c, answerer, state, mods[leg], sent[i], world))
                stepper.command(leg, now, now)
            outs_last = outs
            if _record(series, state, outs, world) and stop_on_fall:
                break
            if coordination is not None:
                mods = coordination.update(dict(zip(LEGS, outs)))
                for leg, answerer in zip(LEGS, answerers):
                    if answerer.modulation_ns is not None:
                        answerer.on_modulation(now)      # the modulation computed from this period
            if push is not None:
                push.update(seconds(state.time_ns), dict(zip(LEGS, outs)), world)
                series.push_applied_at = push.applied_at
            if k < n:
                if not stepper.ready(now):
                    raise RuntimeError("lock-step protocol: not every leg answered in the in-process runner")
                world.step()
                state = world.state()
        return series
    finally:
        world.close()


def _answer(i: int, core, answerer: Answerer, state, mods, sent: collections.deque, world: World):
    """Leg i's controller answers the state as its node would; the world gets the command answering the state
    len(sent) - 1 periods ago (the actuation delay)."""
    d = answerer.decide(state.time_ns, active=True)
    if d.action is not Action.ANSWER:
        raise RuntimeError(f"{LEGS[i]}: lock-step protocol says {d.action.value} in the in-process runner")
    o = core.step(d.dt, state.position[3 * i:3 * i + 3], float(state.foot_force[i]), *mods)
    sent.append(o)
    a = sent[0]
    world.set_command(i, a.q_hat, a.qd_hat, a.kp, a.kd)
    return o


def _record(series: Series, state, outs, world: World) -> bool:
    """Append one control period to the series, as the graph's topics carry it; True if the robot has fallen."""
    roll, pitch, yaw = roll_pitch_yaw(state.base_orientation)
    q = state.base_orientation                    # what /odom carries, as the Series reads it
    bp = frames.base_link_position(state.base_position, q)
    vx = frames.world_velocity(q, frames.base_link_twist(q, state.base_linear_velocity,
                                                         state.base_angular_velocity)[0])[0]
    series.t.append(seconds(state.time_ns))
    series.stance.append([o.stance for o in outs])
    series.phi.append([o.phi for o in outs])
    series.f_n.append(list(state.foot_force))
    series.chi.append([o.chi for o in outs])
    series.base.append([bp[0], bp[1], bp[2], roll, pitch, yaw, vx])
    series.joints.append(list(state.position))
    series.power.append(float(sum(leg_power(state.effort[3 * i:3 * i + 3], state.velocity[3 * i:3 * i + 3])
                                  for i in range(len(LEGS)))))
    ground = world.ground.height_at(bp[0])
    series.ground.append(ground)
    return fallen(bp[2] - ground, roll, pitch)
