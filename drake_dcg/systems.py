"""Drake systems: words to constraints (`LanguageGrounder`), constraints to a desired robot
state (`ConstraintPlanner`), and the whole diagram (`build_language_diagram`).

Heavy work (grounding, planning) runs in unrestricted update events and lands
in abstract state; output Calc methods only read that state (they may run many
times per step). Compose a language-driven robot like this::

    diagram, handles = build_language_diagram(scene, model, replan_period=0.5)
    simulator = handles.make_simulator(diagram)          # moving objects already glide
    diagram.GetInputPort("instruction").FixValue(simulator.get_mutable_context(), "go to the red box")
    status = advance_until_done(simulator, handles.planner)
    print(status.state, status.message)                  # "done", or "failed" and why

In your own diagram: `LanguageGrounder.AddToBuilder`, `ConstraintPlanner.AddToBuilder`,
connect `grounder.constraints_output` to `planner.constraints_input`; read
`planner.status_output` (a `PlannerStatus`) and `grounder.error_output` (tutorial 3).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (BasicVector, Context, DiagramBuilder, EventStatus, LeafSystem, State)
from pydrake.systems.primitives import ConstantValueSource

from drake_dcg.planning.planner import PlannerOptions, PlanResult, plan
from drake_dcg.scene.schema import Scene
from drake_dcg.symbols import Constraint, stage_constraints, stages_of
from drake_dcg.world import WorldModel


@dataclass(frozen=True)
class ConstraintSpec:
    """A grounded constraint set as one typed abstract value (with its probabilities).

    Stages (SPEC 8.2) live in the constraints' `stage` fields; alternatives
    (SPEC 8.3) in `alternatives`, most probable first, `constraints` being the
    first of them. `error`: why grounding failed (the set is then empty).
    """

    constraints: tuple[Constraint, ...] = ()
    probabilities: tuple[float, ...] = ()
    instruction: str = ""
    error: str | None = None
    alternatives: tuple[tuple[Constraint, ...], ...] = ()
    speed: float = 1.0  # SPEC 9.4 manner ("slowly": 0.5): the planner scales its speed limits by it

    @staticmethod
    def of(constraints: Sequence[Constraint], instruction: str = "",
           alternatives: Sequence[Sequence[Constraint]] = ()) -> "ConstraintSpec":
        """A spec of a hand-built set, or of hand-built alternatives (then `constraints` may be empty)."""
        alts = tuple(tuple(dict.fromkeys(a)) for a in alternatives)
        alts = tuple(dict.fromkeys(alts))
        cs = tuple(dict.fromkeys(constraints)) or (alts[0] if alts else ())
        if len(alts) == 1:
            alts = ()
        return ConstraintSpec(cs, tuple(1.0 for _ in cs), instruction, alternatives=alts)

    @property
    def sets(self) -> tuple[tuple[Constraint, ...], ...]:
        """Every alternative set (just `constraints` when there are no alternatives)."""
        return self.alternatives if len(self.alternatives) >= 2 else ((self.constraints,) if self.constraints else ())

    @property
    def stages(self) -> int:
        return stages_of(self.constraints) if self.constraints else 0


def _world_from_state(plant, scratch: Context, scene: Scene, x: np.ndarray) -> WorldModel:
    plant.SetPositionsAndVelocities(scratch, x)
    # SPEC 9.1 / 9.2: a replan keeps `start` and viewer frames where the instruction began.
    return replace(WorldModel.from_plant_context(plant, scratch, scene), start_pose=tuple(scene.robot_pose))


def _ground(model: Any, text: str, world: WorldModel, answer: str | None = None):
    """A grounding model of drake_dcg.inference grounds stages and alternatives through
    inference.alternatives (SPEC 8.2, 8.3); any other object through its own `.ground`.
    Where several readings fit, the result's `question` is set (SPEC 9.7; `answer` picks one)."""
    from drake_dcg.inference.dcg import DCG

    if isinstance(model, DCG):
        from drake_dcg.inference.front_end import understand as ground_instruction  # SPEC 9.4-9.7

        return ground_instruction(model, text, world, answer=answer)
    return model.ground(text, world)


def no_question():
    """The `question` port's value when nothing is asked: a Question with no text and no options."""
    from drake_dcg.inference.questions import Question

    return Question("", ())


class LanguageGrounder(LeafSystem):
    """Grounds the instruction on its input into a `ConstraintSpec`, whenever the instruction changes.

    `model` is any object with `.ground(instruction, world)` returning a result
    with `.constraints`, a list of (Constraint, probability). Grounding runs in
    an initialization event and in a periodic check (`check_period` s) that
    fires only when the instruction differs from the last one grounded.

    .. pydrake_system::

        name: LanguageGrounder
        input_ports:
        - instruction
        - plant_state
        - answer (optional)
        output_ports:
        - constraints
        - error
        - question

    SPEC 9.7: where several readings fit, the `question` output holds the Question (its
    `text` and numbered `options`; empty text when none) and the constraints are empty: an
    instruction waiting for an answer plans nothing. A new value on the optional `answer`
    input (a number or words of an option) grounds the instruction with that answer; an
    answer given before the question was asked does not count.
    """

    def __init__(self, *, model: Any, plant, scene: Scene, check_period: float = 0.1):
        super().__init__()
        self._model, self._plant, self._scene = model, plant, scene
        self._scratch = plant.CreateDefaultContext()
        self.instruction_input = self.DeclareAbstractInputPort("instruction", AbstractValue.Make(""))
        self.plant_state_input = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._spec = self.DeclareAbstractState(AbstractValue.Make(ConstraintSpec()))
        self._last = self.DeclareAbstractState(AbstractValue.Make("\x00unset"))
        self.answer_input = self.DeclareAbstractInputPort("answer", AbstractValue.Make(""))
        self._question = self.DeclareAbstractState(AbstractValue.Make(no_question()))
        self._last_answer = self.DeclareAbstractState(AbstractValue.Make(""))  # the answer input last seen
        self.constraints_output = self.DeclareAbstractOutputPort(
            "constraints", lambda: AbstractValue.Make(ConstraintSpec()), self._calc_constraints,
            {self.abstract_state_ticket(self._spec)})
        # Why the last instruction could not be grounded ("" when it was).
        self.error_output = self.DeclareAbstractOutputPort(
            "error", lambda: AbstractValue.Make(""), self._calc_error, {self.abstract_state_ticket(self._spec)})
        # SPEC 9.7: the question the instruction raises (empty text when none).
        self.question_output = self.DeclareAbstractOutputPort(
            "question", lambda: AbstractValue.Make(no_question()), self._calc_question,
            {self.abstract_state_ticket(self._question)})
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(check_period, 0.0, self._update)

    def _update(self, context: Context, state: State) -> EventStatus:
        if not self.instruction_input.HasValue(context):
            return EventStatus.DidNothing()
        text = self.instruction_input.Eval(context)
        answer = self.answer_input.Eval(context) if self.answer_input.HasValue(context) else ""
        new_text = text != context.get_abstract_state(self._last).get_value()
        asked = bool(context.get_abstract_state(self._question).get_value().text)
        new_answer = asked and answer != context.get_abstract_state(self._last_answer).get_value()
        if not new_text and not new_answer:
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._last).set_value(text)
        state.get_mutable_abstract_state(self._last_answer).set_value(answer)
        spec, question = self.ground_asking(text, self.plant_state_input.Eval(context),
                                            answer if new_answer and not new_text and answer.strip() else None)
        state.get_mutable_abstract_state(self._spec).set_value(spec)
        state.get_mutable_abstract_state(self._question).set_value(question)
        return EventStatus.Succeeded()

    def ground(self, text: str, plant_state: np.ndarray) -> ConstraintSpec:
        """Ground `text` in the world read from the plant state (errors land in `spec.error`; a
        question is an empty spec, see `ground_asking`)."""
        return self.ground_asking(text, plant_state)[0]

    def ground_asking(self, text: str, plant_state: np.ndarray, answer: str | None = None):
        """(spec, question): the spec is empty while the instruction asks (SPEC 9.7)."""
        if not text.strip():
            return ConstraintSpec(instruction=text), no_question()
        world = _world_from_state(self._plant, self._scratch, self._scene, np.asarray(plant_state))
        try:
            result = _ground(self._model, text, world, answer)
        except ValueError as e:  # typed input errors of the language layers
            # an answer that picks none: said in `error`, the question still waits
            return ConstraintSpec(instruction=text, error=str(e)), getattr(e, "question", None) or no_question()
        if getattr(result, "question", None) is not None:  # waiting for an answer: plans nothing
            return ConstraintSpec(instruction=text), result.question
        return self._spec_of(text, result), no_question()

    @staticmethod
    def _spec_of(text: str, result) -> ConstraintSpec:
        pairs = list(result.constraints)
        alternatives = tuple(tuple(c for c, _ in alt) for alt in getattr(result, "alternatives", ()) or ())
        return ConstraintSpec(tuple(c for c, _ in pairs), tuple(float(p) for _, p in pairs), text,
                              alternatives=alternatives if len(alternatives) >= 2 else (),
                              speed=float((getattr(result, "extra", None) or {}).get("speed", 1.0)))

    def _calc_constraints(self, context: Context, output) -> None:
        output.set_value(context.get_abstract_state(self._spec).get_value())

    def _calc_error(self, context: Context, output) -> None:
        output.set_value(context.get_abstract_state(self._spec).get_value().error or "")

    def _calc_question(self, context: Context, output) -> None:
        output.set_value(context.get_abstract_state(self._question).get_value())

    @staticmethod
    def AddToBuilder(*, builder: DiagramBuilder, model: Any, parts, scene: Scene,
                     check_period: float = 0.1) -> "LanguageGrounder":
        """Add a grounder reading `parts.plant`'s state; the instruction input is left to the caller."""
        grounder = builder.AddSystem(LanguageGrounder(model=model, plant=parts.plant, scene=scene,
                                                      check_period=check_period))
        grounder.set_name("language_grounder")
        builder.Connect(parts.plant.get_state_output_port(), grounder.plant_state_input)
        return grounder


@dataclass(frozen=True)
class PlannerStatus:
    """What the planner is doing, on its `status` output port.

    state: "idle" (no constraints yet), "planning" (a set arrived, not yet
    planned), "tracking" (a motion runs), "done" (the last stage ended; the
    robot holds still), "failed" (no plan; `message` says why and the robot
    holds where it was). stage: the active stage (1..stages; 0 before any);
    chosen: the executed alternative's index (None with one set); replans:
    periodic re-plans of the current set (not its first plan, nor a next stage's).
    """

    state: str = "idle"
    stage: int = 0
    stages: int = 0
    message: str = ""
    chosen: int | None = None
    replans: int = 0
    phase: str = ""   # SPEC 9.8 sets: reaching, grasping, carrying, placing (or moving) while tracking

    @property
    def failed(self) -> bool:
        return self.state == "failed"

    @property
    def done(self) -> bool:
        return self.state in ("done", "failed")


@dataclass
class _PlannerState:
    """Abstract state of ConstraintPlanner: the plan being tracked and what it was planned for.

    `plan` covers stages plan_stage0 .. plan_stage0 + len(rel_ends) - 1 of `constraints`
    (the chosen alternative); rel_ends are their ends on the plan's clock, which began at
    start_time. stage_ends: the times stages actually ended, on the simulation clock.
    """

    spec: ConstraintSpec | None = None
    constraints: tuple[Constraint, ...] = ()
    chosen: int | None = None
    outcomes: list = field(default_factory=list)   # AlternativeOutcome.to_json() of every alternative
    plan: PlanResult | None = None
    plan_stage0: int = 1
    rel_ends: list = field(default_factory=list)
    start_time: float = 0.0
    hold_q: np.ndarray | None = None
    last_plan_time: float = -1e9
    state: str = "idle"
    message: str = ""
    plans: int = 0
    replans: int = 0   # periodic re-plans (not the first plan, nor a next stage's)
    history: list = field(default_factory=list)  # (time, success, solve_s) of every planning call
    stage_ends: list = field(default_factory=list)
    done_time: float | None = None

    @property
    def stages(self) -> int:
        return stages_of(self.constraints) if self.constraints else 0

    def copy(self) -> "_PlannerState":
        # Plans hold Drake trajectories; sharing them between context copies is safe (read only).
        return replace(self, outcomes=list(self.outcomes), rel_ends=list(self.rel_ends),
                       hold_q=None if self.hold_q is None else self.hold_q.copy(), history=list(self.history),
                       stage_ends=list(self.stage_ends))

    def __deepcopy__(self, memo):
        return self.copy()


# A stage ends when its plan has; replanning stops this close to a stage's end (a new plan of a
# moving robot is never shorter than its stop, and would otherwise push the end on forever).
_REPLAN_MARGIN_S = 0.25


class ConstraintPlanner(LeafSystem):
    """Plans a motion whenever the constraint set on its input changes, and outputs the desired robot
    state [q; v] (the robot's actuator order) along it.

    - Alternatives (`ConstraintSpec.alternatives`): each is planned, the one with the shortest
      planned motion executed (`PlannerStatus.chosen`).
    - Stages: the motion passes the stages in order; `status` says which is active.
    - With `replan_period`, the current stage is replanned from the measured position and
      velocity every period while it runs (moving objects re-predicted); a replan from where the
      stage already holds keeps the robot there; after the motion, replanning goes on while an
      object of the last stage keeps moving (a moving target is followed; `follow_moving=False`
      ends the motion with its last plan, as `run --replan` does).
    - A failed plan leaves the robot holding still, with the reason on `status`.
    - `motion_done(context)` says when the motion is over (done, or failed).

    .. pydrake_system::

        name: ConstraintPlanner
        input_ports:
        - constraints
        - plant_state
        output_ports:
        - desired_state
        - status
    """

    def __init__(self, *, plant, robot_instance, scene: Scene, replan_period: float | None = None,
                 check_period: float = 0.05, options: PlannerOptions | None = None,
                 initial_plan: PlanResult | None = None, follow_moving: bool = True):
        super().__init__()
        from drake_dcg.scene.build import actuated_joint_names

        self._follow_moving = follow_moving
        self._plant, self._robot, self._scene = plant, robot_instance, scene
        self._options = options or PlannerOptions()
        self._replan_period = replan_period
        self._scratch = plant.CreateDefaultContext()
        self._order = actuated_joint_names(plant, robot_instance)
        # Positions of the robot's joints (by name) in the full plant state.
        self._q_index = {plant.get_joint(j).name(): plant.get_joint(j).position_start()
                         for j in plant.GetJointIndices(robot_instance) if plant.get_joint(j).num_positions() == 1}
        self._v_index = {plant.get_joint(j).name(): plant.get_joint(j).velocity_start()
                         for j in plant.GetJointIndices(robot_instance) if plant.get_joint(j).num_velocities() == 1}
        self._nq = plant.num_positions()
        self.constraints_input = self.DeclareAbstractInputPort("constraints", AbstractValue.Make(ConstraintSpec()))
        self.plant_state_input = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._state = self.DeclareAbstractState(AbstractValue.Make(_PlannerState()))
        n = len(self._order)
        self.desired_state_output = self.DeclareVectorOutputPort(
            "desired_state", 2 * n, self._calc_desired, {self.abstract_state_ticket(self._state),
                                                         self.time_ticket()})
        self.status_output = self.DeclareAbstractOutputPort(
            "status", lambda: AbstractValue.Make(PlannerStatus()), self._calc_status,
            {self.abstract_state_ticket(self._state)})
        self._initial_plan = initial_plan
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(check_period, 0.0, self._update)

    # -- events ---------------------------------------------------------------------
    def _update(self, context: Context, state: State) -> EventStatus:
        st: _PlannerState = context.get_abstract_state(self._state).get_value()
        x = self.plant_state_input.Eval(context)
        t = context.get_time()
        spec = self.constraints_input.Eval(context) if self.constraints_input.HasValue(context) else None
        new = st.copy()
        if new.hold_q is None:
            new.hold_q = self._robot_q(x)
        changed = spec is not None and (st.spec is None or spec.sets != st.spec.sets or spec.error != st.spec.error)
        if changed:
            self._start_set(new, spec, x, t)
        elif not self._follow(new, x, t) and st.hold_q is not None:
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._state).set_value(new)
        return EventStatus.Succeeded()

    def _start_set(self, st: _PlannerState, spec: ConstraintSpec, x, t: float) -> None:
        """A new set (or alternatives) on the input: choose and plan it from the measured state."""
        st.spec, st.plans, st.replans, st.history, st.stage_ends, st.done_time = spec, 0, 0, [], [], None
        st.chosen, st.outcomes, st.plan_stage0, st.last_plan_time = None, [], 1, t
        if not spec.constraints:
            st.constraints, st.plan, st.hold_q = (), None, self._robot_q(x)
            st.state, st.message = ("failed", spec.error) if spec.error else ("idle", "no constraints")
            return
        if self._initial_plan is not None and t == 0.0 and len(spec.sets) == 1:
            st.constraints, st.plan, st.start_time, st.plans = spec.constraints, self._initial_plan, t, 1
            st.rel_ends = _rel_ends(self._initial_plan, 1, self._opts(st))
            st.state, st.message = "tracking", "initial plan"
            return
        world = _world_from_state(self._plant, self._scratch, self._scene, x)
        q0, v0 = self._planning_start(x)
        if len(spec.sets) > 1:
            from drake_dcg.planning.alternatives import plan_alternatives

            # In this process: a simulation's update event is no place to fork.
            ap = plan_alternatives(world, spec.sets, options=self._opts(st), workers=1)
            st.outcomes = ap.to_json()
            st.chosen = ap.chosen
            st.constraints = spec.sets[ap.chosen] if ap.chosen is not None else spec.constraints
            self._accept(st, ap.result, x, t, stage0=1)
            return
        st.constraints = spec.constraints
        self._accept(st, self._plan(world, st.constraints, q0, v0, self._opts(st)), x, t, stage0=1)

    def _opts(self, st: _PlannerState) -> PlannerOptions:
        """The planner's options with the instruction's speed (SPEC 9.4 "slowly" halves the limits)."""
        from drake_dcg.planning.planner import scaled_speed

        return scaled_speed(self._options, st.spec.speed if st.spec is not None else 1.0)

    def _plan(self, world, constraints, q0, v0, options: PlannerOptions | None = None) -> PlanResult:
        from drake_dcg.planning import manipulation

        if manipulation.is_manipulation_set(constraints):  # SPEC 9.8: picks and places, fingers included
            scene = replace(self._scene, objects=tuple(world.objects), robot_pose=tuple(world.robot_pose))
            try:
                steps = manipulation.steps_from_constraints(constraints, scene)
                return manipulation.ManipulationPlanner(scene).plan(steps, q_start=q0)
            except manipulation.ManipulationError as e:
                return PlanResult(False, str(e))
        try:
            return plan(world, constraints, options=options or self._options, q_start=q0, v_start=v0)
        except ValueError as e:
            return PlanResult(False, str(e))

    def _accept(self, st: _PlannerState, result: PlanResult, x, t: float, *, stage0: int,
                keep_on_failure: bool = False) -> None:
        st.plans += 1
        st.last_plan_time = t
        st.history.append((t, result.success, result.solve_s))
        if result.success:
            st.plan, st.start_time, st.plan_stage0 = result, t, stage0
            st.rel_ends = _rel_ends(result, stage0, self._opts(st), stages_of(st.constraints))
            st.state, st.message, st.done_time = "tracking", _tracking_message(result, t, stage0), None
        elif keep_on_failure and st.plan is not None:
            st.message = f"replan failed, kept the previous plan: {result.message}"
        else:
            st.plan, st.hold_q, st.state, st.message = None, self._robot_q(x), "failed", result.message

    def _stage_plan(self, st: _PlannerState, stage: int, x, t: float, keep_on_failure: bool) -> PlanResult:
        """Plan stage `stage` alone (its constraints and the stage-less ones) from the measured state."""
        K = stages_of(st.constraints)
        cs = stage_constraints(st.constraints, stage) if K > 1 else list(st.constraints)
        cs = [c.with_stage(None) for c in cs]
        base = self._opts(st)
        opts = base if stage == K else replace(base, settle_s=base.stage_dwell_s)
        world = _world_from_state(self._plant, self._scratch, self._scene, x)
        q0, v0 = self._planning_start(x)
        try:
            return plan(world, cs, options=opts, q_start=q0, v_start=v0)
        except ValueError as e:
            return PlanResult(False, str(e))

    def _follow(self, st: _PlannerState, x, t: float) -> bool:
        """Stage bookkeeping and replanning at a periodic check; True when the state changed."""
        if st.plan is None or st.state not in ("tracking", "done"):
            return False
        if hasattr(st.plan, "phases"):  # a pick-and-place plan covers every stage; it is not replanned
            passed = sum(1 for e in st.rel_ends if st.start_time + e <= t + 1e-9)
            K = stages_of(st.constraints)
            changed = False
            while len(st.stage_ends) < min(passed, K - 1):
                st.stage_ends.append(st.start_time + st.rel_ends[len(st.stage_ends)])
                changed = True
            if passed >= len(st.rel_ends) and st.state != "done":
                st.state, st.done_time, changed = "done", st.start_time + st.rel_ends[-1], True
            return changed
        K = stages_of(st.constraints)
        changed = False
        passed = sum(1 for e in st.rel_ends if st.start_time + e <= t + 1e-9)
        # Stages that ended since the last check, at the times their plans ended.
        while len(st.stage_ends) < min(st.plan_stage0 - 1 + passed, K - 1):
            i = len(st.stage_ends) - (st.plan_stage0 - 1)
            st.stage_ends.append(st.start_time + st.rel_ends[i])
            changed = True
        stage = st.plan_stage0 + passed
        covered = st.plan_stage0 + len(st.rel_ends) - 1
        if stage > K:
            if st.state != "done":
                st.state, st.done_time, changed = "done", st.start_time + st.rel_ends[-1], True
                st.message = f"the motion ended at t={st.done_time:.2f} s; the robot holds still"
            if (self._replan_period and self._follow_moving and t - st.last_plan_time >= self._replan_period - 1e-9
                    and self._chasing(st, x)):
                result = self._stage_plan(st, K, x, t, keep_on_failure=True)
                st.last_plan_time = t
                st.replans += 1
                if result.success and not result.holds_at_start:
                    self._accept(st, result, x, t, stage0=K)
                    st.history[-1] = (t, True, result.solve_s)
                else:
                    st.plans += 1
                    st.history.append((t, result.success, result.solve_s))
                changed = True
            return changed
        if stage > covered:  # the next stage begins: plan it from where the robot is
            self._accept(st, self._stage_plan(st, stage, x, t, False), x, t, stage0=stage)
            return True
        stage_end = st.start_time + st.rel_ends[stage - st.plan_stage0]
        if (self._replan_period and t - st.last_plan_time >= self._replan_period - 1e-9
                and t < stage_end - _REPLAN_MARGIN_S):
            result = self._stage_plan(st, stage, x, t, keep_on_failure=True)
            st.replans += 1
            if result.success and result.holds_at_start:
                # The stage already holds where the robot is: it ends here, the robot stays.
                st.plans += 1
                st.history.append((t, True, result.solve_s))
                st.last_plan_time = t
                st.hold_q = self._robot_q(x)
                st.plan, st.start_time, st.plan_stage0 = result, t, stage
                st.rel_ends = [0.0]
                if stage == K:
                    st.state, st.done_time = "done", t
            else:
                self._accept(st, result, x, t, stage0=stage, keep_on_failure=True)
            return True
        return changed

    def _chasing(self, st: _PlannerState, x) -> bool:
        """Whether an object the last stage relates to is still moving (measured)."""
        K = stages_of(st.constraints)
        names = {c.child for c in stage_constraints(st.constraints, K) if not c.is_implicit_collision}
        world = _world_from_state(self._plant, self._scratch, self._scene, x)
        from drake_dcg.planning.prediction import is_moving

        return any(is_moving(world.object(n), eps=0.02) for n in names if n in world.names)

    def _robot_q(self, x) -> np.ndarray:
        return np.array([x[self._q_index[n]] for n in self._order])

    def _planning_start(self, x):
        """The measured robot q, v in the planning plant's joint order (robot joints only, by name)."""
        names = self._planning_names()
        q = np.array([x[self._q_index[n]] for n in names])
        v = np.array([x[self._nq + self._v_index[n]] for n in names])
        return q, v

    def _planning_names(self) -> list[str]:
        if not hasattr(self, "_pnames"):
            from drake_dcg.planning.planner import _joint_names
            from drake_dcg.scene.build import build_planning_plant

            pp = build_planning_plant(self._scene.robot, [], robot_pose=self._scene.robot_pose)
            self._pnames = _joint_names(pp.plant)
        return self._pnames

    # -- output -----------------------------------------------------------------------
    def _calc_desired(self, context: Context, output: BasicVector) -> None:
        st: _PlannerState = context.get_abstract_state(self._state).get_value()
        n = len(self._order)
        if st.plan is None or st.plan.trajectory is None or st.plan.holds_at_start and st.rel_ends == [0.0]:
            q = st.hold_q if st.hold_q is not None else np.zeros(n)
            output.SetFromVector(np.concatenate([q, np.zeros(n)]))
            return
        traj = st.plan.trajectory
        tau = min(max(context.get_time() - st.start_time + traj.start_time(), traj.start_time()), traj.end_time())
        q = np.asarray(traj.value(tau)).ravel()
        v = np.asarray(traj.EvalDerivative(tau, 1)).ravel() if tau < traj.end_time() else np.zeros_like(q)
        names = st.plan.joint_names
        idx = [names.index(j) for j in self._order]
        output.SetFromVector(np.concatenate([q[idx], v[idx]]))

    def _calc_status(self, context: Context, output) -> None:
        output.set_value(self.status(context))

    # -- queries ----------------------------------------------------------------------
    def status(self, context: Context) -> PlannerStatus:
        """The planner's state, active stage, message, chosen alternative and replans."""
        st = self.planner_state(context)
        K = st.stages
        if st.plan is None:
            stage = 0
        elif st.state == "done":
            stage = K
        else:
            passed = sum(1 for e in st.rel_ends if st.start_time + e <= context.get_time() + 1e-9)
            stage = min(st.plan_stage0 + passed, K)
        state = st.state
        if state == "idle" and self.constraints_input.HasValue(context):
            spec = self.constraints_input.Eval(context)
            if spec.constraints and spec is not st.spec:
                state = "planning"
        phase = ""
        if st.plan is not None and hasattr(st.plan, "phase_at") and state == "tracking":
            current = st.plan.phase_at(context.get_time() - st.start_time)
            phase = current.status if current is not None else ""
        return PlannerStatus(state, stage, K, st.message, st.chosen, st.replans, phase)

    def planner_state(self, context: Context) -> _PlannerState:
        return context.get_abstract_state(self._state).get_value()

    def motion_done(self, context: Context) -> bool:
        """True once the motion is over: the last stage ended (and no moving target is being
        followed), or planning (or grounding) failed. Not before a set has arrived ("idle")."""
        return self.planner_state(context).state in ("done", "failed")

    def plan_end_time(self, context: Context) -> float | None:
        """When the current plan ends on the simulation clock (None without a plan); when the
        motion is done, the time it was done."""
        st = self.planner_state(context)
        if st.state == "done" and st.done_time is not None:
            return st.done_time
        if st.plan is None or not st.rel_ends:
            return None
        return st.start_time + st.rel_ends[-1]

    def stage_end_times(self, context: Context, t_last: float) -> list[float] | None:
        """t_1 .. t_K of the motion so far (SPEC 8.2), t_K = t_last; None for a one-stage set."""
        st = self.planner_state(context)
        K = st.stages
        if K < 2:
            return None
        ends = list(st.stage_ends[:K - 1])
        ends += [t_last] * (K - len(ends))
        return ends

    @staticmethod
    def AddToBuilder(*, builder: DiagramBuilder, parts, scene: Scene, replan_period: float | None = None,
                     options: PlannerOptions | None = None, initial_plan: PlanResult | None = None,
                     follow_moving: bool = True) -> "ConstraintPlanner":
        """Add a planner reading `parts.plant`'s state and driving the robot's desired-state port."""
        planner = builder.AddSystem(ConstraintPlanner(plant=parts.plant, robot_instance=parts.robot_instance,
                                                      scene=scene, replan_period=replan_period, options=options,
                                                      initial_plan=initial_plan, follow_moving=follow_moving))
        planner.set_name("constraint_planner")
        builder.Connect(parts.plant.get_state_output_port(), planner.plant_state_input)
        builder.Connect(planner.desired_state_output, parts.desired_state_input_port)
        return planner


def _rel_ends(result: PlanResult, stage0: int, options: PlannerOptions, stages: int = 1) -> list[float]:
    """Ends of the stages a plan covers, on its own clock: a staged plan's stage_ends; a one-stage
    plan of an intermediate stage ends after the rest of `stage_dwell_s`."""
    if result.stage_ends:
        return list(result.stage_ends)
    if stage0 < stages:
        return [result.duration_s + options.stage_dwell_s]
    return [result.duration_s]


def constant_constraints(builder: DiagramBuilder, constraints: Sequence[Constraint], instruction: str = ""):
    """A source of a fixed ConstraintSpec (plan a given set with the ConstraintPlanner)."""
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(ConstraintSpec.of(constraints, instruction))))
    src.set_name("constraints_source")
    return src


def make_simulator(diagram, parts):
    """A `Simulator` of a diagram holding `add_scene_to_builder`'s parts, its context ready: the
    scene's moving objects already glide at their velocities (no `set_initial_state` to write)."""
    from pydrake.systems.analysis import Simulator

    from drake_dcg.scene.build import set_initial_state

    simulator = Simulator(diagram)
    set_initial_state(parts, simulator.get_mutable_context())
    return simulator


def advance_until_done(simulator, planner: "ConstraintPlanner", *, settle_s: float = 0.5, cap_s: float = 60.0,
                       step_s: float = 0.1, idle_s: float = 1.0, on_step=None) -> PlannerStatus:
    """Advance until the planner's motion is over (`motion_done`) and `settle_s` more, or until
    `cap_s` (a time of the simulation, not a duration), or after `idle_s` with nothing to do (no
    constraints arrived); `on_step(context)` runs after every step (to sample, print, ...).
    Returns the status.

    It continues the simulation where it stands: call it again after fixing a new instruction
    and it goes on from the current time (the simulator initialises itself once, on its first
    AdvanceTo; a second Initialize would re-run the initialisation events, re-planning).
    """
    context = simulator.get_mutable_context()
    pctx = planner.GetMyContextFromRoot(context)
    idle_since = None
    while True:
        t = context.get_time()
        if t >= cap_s - 1e-9:
            break
        if planner.motion_done(pctx):
            end = planner.plan_end_time(pctx)
            if end is None or t >= end + settle_s - 1e-9:
                break
        if planner.status(pctx).state == "idle":
            idle_since = t if idle_since is None else idle_since
            if t - idle_since >= idle_s - 1e-9:
                break
        else:
            idle_since = None
        simulator.AdvanceTo(min(t + step_s, cap_s))
        if on_step is not None:
            on_step(context)
    return planner.status(pctx)


def _tracking_message(result, t: float, stage: int) -> str:
    """What the status says while a plan runs: its length and when it was made (not "ok")."""
    stages = f" from stage {stage}" if stage > 1 else ""
    return f"tracking a {result.duration_s:.2f} s plan made at t={t:.2f} s{stages}"


@dataclass
class LanguageDiagram:
    """Handles into the diagram of `build_language_diagram`."""

    parts: Any
    grounder: LanguageGrounder
    planner: ConstraintPlanner
    visualizer: Any = None

    def make_simulator(self, diagram):
        """`make_simulator(diagram, self.parts)`: moving objects already moving."""
        return make_simulator(diagram, self.parts)

    def status(self, root_context) -> PlannerStatus:
        return self.planner.status(self.planner.GetMyContextFromRoot(root_context))


def build_language_diagram(scene: Scene, model: Any, *, meshcat=None, replan_period: float | None = None,
                           options: PlannerOptions | None = None):
    """The simulated scene driven by words: instruction -> LanguageGrounder -> ConstraintPlanner -> robot.

    Returns (diagram, LanguageDiagram). The diagram exports the grounder's
    "instruction" input, its "constraints" and "grounder_error" outputs and the
    planner's "status" (`PlannerStatus`). One way to run it::

        diagram, handles = build_language_diagram(scene, model, replan_period=0.5)
        simulator = handles.make_simulator(diagram)        # moving objects glide
        diagram.GetInputPort("instruction").FixValue(simulator.get_mutable_context(), "go to the red box")
        status = advance_until_done(simulator, handles.planner)   # "done", or "failed" with a message
    """
    from drake_dcg.scene.build import add_scene_to_builder

    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    grounder = LanguageGrounder.AddToBuilder(builder=builder, model=model, parts=parts, scene=scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=replan_period,
                                             options=options)
    builder.Connect(grounder.constraints_output, planner.constraints_input)
    builder.ExportInput(grounder.instruction_input, "instruction")
    builder.ExportOutput(grounder.constraints_output, "constraints")
    builder.ExportOutput(grounder.error_output, "grounder_error")
    builder.ExportInput(grounder.answer_input, "answer")        # SPEC 9.7 (optional to fix)
    builder.ExportOutput(grounder.question_output, "question")
    builder.ExportOutput(planner.status_output, "status")
    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        visualizer = MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()
    diagram.set_name(f"drake_dcg_language_{scene.robot}")
    return diagram, LanguageDiagram(parts, grounder, planner, visualizer)
