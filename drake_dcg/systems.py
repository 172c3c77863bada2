"""Drake systems: words to constraints (`LanguageGrounder`), constraints to a desired robot
state (`ConstraintPlanner`), and the whole diagram (`build_language_diagram`).

Heavy work (grounding, planning) runs in unrestricted update events and lands
in abstract state; output Calc methods only read that state (they may run many
times per step). Compose a language-driven robot in three lines::

    diagram, handles = build_language_diagram(scene, model)
    simulator = Simulator(diagram); diagram.GetInputPort("instruction").FixValue(
        simulator.get_mutable_context(), "go to the red box")
    simulator.AdvanceTo(8.0)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (BasicVector, Context, DiagramBuilder, EventStatus, LeafSystem, State)
from pydrake.systems.primitives import ConstantValueSource

from drake_dcg.planning.planner import PlannerOptions, PlanResult, plan
from drake_dcg.scene.schema import Scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel


@dataclass(frozen=True)
class ConstraintSpec:
    """A grounded constraint set as one typed abstract value (with its probabilities)."""

    constraints: tuple[Constraint, ...] = ()
    probabilities: tuple[float, ...] = ()
    instruction: str = ""
    error: str | None = None  # why grounding failed (the set is then empty)

    @staticmethod
    def of(constraints: Sequence[Constraint], instruction: str = "") -> "ConstraintSpec":
        cs = tuple(dict.fromkeys(constraints))
        return ConstraintSpec(cs, tuple(1.0 for _ in cs), instruction)


def _world_from_state(plant, scratch: Context, scene: Scene, x: np.ndarray) -> WorldModel:
    plant.SetPositionsAndVelocities(scratch, x)
    return WorldModel.from_plant_context(plant, scratch, scene)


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
        output_ports:
        - constraints
    """

    def __init__(self, *, model: Any, plant, scene: Scene, check_period: float = 0.1):
        super().__init__()
        self._model, self._plant, self._scene = model, plant, scene
        self._scratch = plant.CreateDefaultContext()
        self.instruction_input = self.DeclareAbstractInputPort("instruction", AbstractValue.Make(""))
        self.plant_state_input = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._spec = self.DeclareAbstractState(AbstractValue.Make(ConstraintSpec()))
        self._last = self.DeclareAbstractState(AbstractValue.Make("\x00unset"))
        self.constraints_output = self.DeclareAbstractOutputPort(
            "constraints", lambda: AbstractValue.Make(ConstraintSpec()), self._calc_constraints,
            {self.abstract_state_ticket(self._spec)})
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(check_period, 0.0, self._update)

    def _update(self, context: Context, state: State) -> EventStatus:
        if not self.instruction_input.HasValue(context):
            return EventStatus.DidNothing()
        text = self.instruction_input.Eval(context)
        if text == context.get_abstract_state(self._last).get_value():
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._last).set_value(text)
        spec = self.ground(text, self.plant_state_input.Eval(context))
        state.get_mutable_abstract_state(self._spec).set_value(spec)
        return EventStatus.Succeeded()

    def ground(self, text: str, plant_state: np.ndarray) -> ConstraintSpec:
        """Ground `text` in the world read from the plant state (errors land in `spec.error`)."""
        if not text.strip():
            return ConstraintSpec(instruction=text)
        world = _world_from_state(self._plant, self._scratch, self._scene, np.asarray(plant_state))
        try:
            result = self._model.ground(text, world)
        except ValueError as e:  # typed input errors of the language layers
            return ConstraintSpec(instruction=text, error=str(e))
        pairs = list(result.constraints)
        return ConstraintSpec(tuple(c for c, _ in pairs), tuple(float(p) for _, p in pairs), text)

    def _calc_constraints(self, context: Context, output) -> None:
        output.set_value(context.get_abstract_state(self._spec).get_value())

    @staticmethod
    def AddToBuilder(*, builder: DiagramBuilder, model: Any, parts, scene: Scene,
                     check_period: float = 0.1) -> "LanguageGrounder":
        """Add a grounder reading `parts.plant`'s state; the instruction input is left to the caller."""
        grounder = builder.AddSystem(LanguageGrounder(model=model, plant=parts.plant, scene=scene,
                                                      check_period=check_period))
        grounder.set_name("language_grounder")
        builder.Connect(parts.plant.get_state_output_port(), grounder.plant_state_input)
        return grounder


@dataclass
class _PlannerState:
    """Abstract state of ConstraintPlanner: the plan being tracked and what it was planned for."""

    spec: ConstraintSpec | None = None
    plan: PlanResult | None = None
    start_time: float = 0.0
    hold_q: np.ndarray | None = None
    last_plan_time: float = -1e9
    message: str = ""
    plans: int = 0
    history: list = field(default_factory=list)  # (time, success, solve_s) of every planning call

    def __deepcopy__(self, memo):
        # Plans hold Drake trajectories; sharing them between context copies is safe (read only).
        return _PlannerState(self.spec, self.plan, self.start_time,
                             None if self.hold_q is None else self.hold_q.copy(), self.last_plan_time,
                             self.message, self.plans, list(self.history))


class ConstraintPlanner(LeafSystem):
    """Plans a motion whenever the constraint set on its input changes, and outputs the desired robot
    state [q; v] (the robot's actuator order) along it; optionally replans every `replan_period` s
    from the measured state while the motion runs (moving objects are re-predicted each time).

    .. pydrake_system::

        name: ConstraintPlanner
        input_ports:
        - constraints
        - plant_state
        output_ports:
        - desired_state
    """

    def __init__(self, *, plant, robot_instance, scene: Scene, replan_period: float | None = None,
                 check_period: float = 0.05, options: PlannerOptions | None = None,
                 initial_plan: PlanResult | None = None):
        super().__init__()
        from drake_dcg.scene.build import actuated_joint_names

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
        self._initial_plan = initial_plan
        self.DeclareInitializationUnrestrictedUpdateEvent(self._update)
        self.DeclarePeriodicUnrestrictedUpdateEvent(check_period, 0.0, self._update)

    # -- events ---------------------------------------------------------------------
    def _update(self, context: Context, state: State) -> EventStatus:
        st: _PlannerState = context.get_abstract_state(self._state).get_value()
        x = self.plant_state_input.Eval(context)
        t = context.get_time()
        spec = self.constraints_input.Eval(context) if self.constraints_input.HasValue(context) else None
        new = _PlannerState(st.spec, st.plan, st.start_time, st.hold_q, st.last_plan_time, st.message,
                            st.plans, list(st.history))
        if new.hold_q is None:
            new.hold_q = self._robot_q(x)
        changed = spec is not None and (st.spec is None or spec.constraints != st.spec.constraints)
        if changed and self._initial_plan is not None and st.plans == 0 and t == 0.0:
            new.spec, new.plan, new.start_time, new.last_plan_time, new.plans = spec, self._initial_plan, t, t, 1
            new.message = "initial plan"
        elif changed:
            new.spec = spec
            self._plan_into(new, spec, x, t)
        elif (self._replan_period and new.plan is not None and new.spec is not None and new.spec.constraints
              and t - new.last_plan_time >= self._replan_period - 1e-9
              and t < new.start_time + new.plan.duration_s - 0.25):
            self._plan_into(new, new.spec, x, t, keep_on_failure=True)
        else:
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._state).set_value(new)
        return EventStatus.Succeeded()

    def _plan_into(self, st: _PlannerState, spec: ConstraintSpec, x, t: float, keep_on_failure=False) -> None:
        st.last_plan_time = t
        if not spec.constraints:
            st.plan, st.hold_q, st.message = None, self._robot_q(x), spec.error or "no constraints"
            return
        world = _world_from_state(self._plant, self._scratch, self._scene, x)
        q0, v0 = self._planning_start(x)
        try:
            result = plan(world, spec.constraints, options=self._options, q_start=q0, v_start=v0)
        except ValueError as e:
            result = PlanResult(False, str(e))
        st.plans += 1
        st.history.append((t, result.success, result.solve_s))
        if result.success:
            st.plan, st.start_time, st.message = result, t, "ok"
        elif not keep_on_failure or st.plan is None:
            st.plan, st.hold_q, st.message = None, self._robot_q(x), result.message
        else:
            st.message = f"replan failed, kept the previous plan: {result.message}"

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
        if st.plan is None or st.plan.trajectory is None:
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

    # -- queries ----------------------------------------------------------------------
    def planner_state(self, context: Context) -> _PlannerState:
        return context.get_abstract_state(self._state).get_value()

    def plan_end_time(self, context: Context) -> float | None:
        st = self.planner_state(context)
        return None if st.plan is None else st.start_time + st.plan.duration_s

    @staticmethod
    def AddToBuilder(*, builder: DiagramBuilder, parts, scene: Scene, replan_period: float | None = None,
                     options: PlannerOptions | None = None, initial_plan: PlanResult | None = None,
                     ) -> "ConstraintPlanner":
        """Add a planner reading `parts.plant`'s state and driving the robot's desired-state port."""
        planner = builder.AddSystem(ConstraintPlanner(plant=parts.plant, robot_instance=parts.robot_instance,
                                                      scene=scene, replan_period=replan_period, options=options,
                                                      initial_plan=initial_plan))
        planner.set_name("constraint_planner")
        builder.Connect(parts.plant.get_state_output_port(), planner.plant_state_input)
        builder.Connect(planner.desired_state_output, parts.desired_state_input_port)
        return planner


def constant_constraints(builder: DiagramBuilder, constraints: Sequence[Constraint], instruction: str = ""):
    """A source of a fixed ConstraintSpec (plan a given set with the ConstraintPlanner)."""
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(ConstraintSpec.of(constraints, instruction))))
    src.set_name("constraints_source")
    return src


@dataclass
class LanguageDiagram:
    """Handles into the diagram of `build_language_diagram`."""

    parts: Any
    grounder: LanguageGrounder
    planner: ConstraintPlanner
    visualizer: Any = None


def build_language_diagram(scene: Scene, model: Any, *, meshcat=None, replan_period: float | None = None,
                           options: PlannerOptions | None = None):
    """The simulated scene driven by words: instruction -> LanguageGrounder -> ConstraintPlanner -> robot.

    Returns (diagram, LanguageDiagram). The diagram exports the grounder's
    "instruction" input and its "constraints" output. Give moving objects their
    velocities with `scene.build.set_initial_state(handles.parts, context)`.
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
    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        visualizer = MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()
    diagram.set_name(f"drake_dcg_language_{scene.robot}")
    return diagram, LanguageDiagram(parts, grounder, planner, visualizer)
