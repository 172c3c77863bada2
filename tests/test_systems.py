"""Drake systems: LanguageGrounder and ConstraintPlanner in a diagram."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_dcg.scene.build import add_scene_to_builder, set_initial_state
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint as C
from drake_dcg.symbols import with_implicit_constraints
from drake_dcg.systems import (ConstraintPlanner, ConstraintSpec, LanguageGrounder, advance_until_done,
                               build_language_diagram, make_simulator,
                               constant_constraints)

SCENE = dict(robot="mobile_manipulator", objects=[
    dict(name="red_box", type="box", color="red", pose=[1.8, 0.8, 0.0]),
    dict(name="green_box", type="box", color="green", pose=[-1.5, -1.0, 0.0])])


@dataclass
class _Grounding:
    constraints: list


class StubModel:
    """Grounds 'go to the X' by name; counts calls; raises a ValueError on anything else."""

    def __init__(self):
        self.calls = []

    def ground(self, instruction, world):
        self.calls.append((instruction, world.robot_pose))
        words = instruction.split()
        if words[:3] != ["go", "to", "the"]:
            raise ValueError(f"stub: cannot ground '{instruction}'")
        name = "_".join(words[3:])
        cs = with_implicit_constraints([C("proximity", "base", name)], world.names)
        return _Grounding([(c, 0.9 if c.relation == "proximity" else 1.0) for c in cs])


def test_constraint_spec_is_one_typed_value():
    spec = ConstraintSpec.of([C("proximity", "base", "red_box"), C("proximity", "base", "red_box")], "x")
    assert spec.constraints == (C("proximity", "base", "red_box"),) and spec.probabilities == (1.0,)
    value = AbstractValue.Make(spec)
    assert value.get_value() == spec
    with pytest.raises(Exception):
        spec.instruction = "y"  # frozen


def test_grounder_runs_only_when_the_instruction_changes():
    scene = parse_scene(SCENE)
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    from drake_dcg.scene.build import hold_robot_still
    hold_robot_still(builder, parts)
    model = StubModel()
    grounder = LanguageGrounder.AddToBuilder(builder=builder, model=model, parts=parts, scene=scene)
    builder.ExportInput(grounder.instruction_input, "instruction")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ctx = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the red box")
    simulator.AdvanceTo(0.35)
    assert [c[0] for c in model.calls] == ["go to the red box"]  # not once per step or per Eval
    gctx = grounder.GetMyContextFromRoot(ctx)
    spec = grounder.constraints_output.Eval(gctx)
    assert C("proximity", "base", "red_box") in spec.constraints
    assert spec.probabilities[spec.constraints.index(C("proximity", "base", "red_box"))] == 0.9
    assert spec.instruction == "go to the red box" and spec.error is None
    diagram.GetInputPort("instruction").FixValue(ctx, "dance")
    simulator.AdvanceTo(0.6)
    spec = grounder.constraints_output.Eval(gctx)
    assert spec.constraints == () and "cannot ground" in spec.error
    assert len(model.calls) == 2
    # The reason is on the grounder's own "error" port ("" while grounding succeeds).
    assert grounder.error_output.Eval(gctx) == "stub: cannot ground 'dance'"
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the green box")
    simulator.AdvanceTo(0.8)
    assert grounder.error_output.Eval(gctx) == ""


@pytest.mark.slow
def test_language_diagram_reaches_the_goal():
    scene = parse_scene(SCENE)
    model = StubModel()
    diagram, handles = build_language_diagram(scene, model)
    simulator = Simulator(diagram)
    ctx = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the red box")
    simulator.AdvanceTo(0.2)
    pctx = handles.planner.GetMyContextFromRoot(ctx)
    end = handles.planner.plan_end_time(pctx)
    assert end is not None, handles.planner.planner_state(pctx).message
    simulator.AdvanceTo(end + 0.5)
    plant = handles.parts.plant
    plant_ctx = plant.GetMyContextFromRoot(ctx)
    p = plant.GetFrameByName("base").CalcPoseInWorld(plant_ctx).translation()
    from drake_dcg.geometry import rect_distance
    assert rect_distance(p[:2], (1.8, 0.8, 0.0), (0.4, 0.4)) <= 0.8
    # A new instruction plans again, from where the robot now is.
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the green box")
    simulator.AdvanceTo(simulator.get_context().get_time() + 0.2)
    end2 = handles.planner.plan_end_time(pctx)
    assert end2 is not None and end2 > end
    assert np.linalg.norm(np.array(model.calls[-1][1][:2]) - p[:2]) < 0.05
    simulator.AdvanceTo(end2 + 0.5)
    p = plant.GetFrameByName("base").CalcPoseInWorld(plant_ctx).translation()
    assert rect_distance(p[:2], (-1.5, -1.0, 0.0), (0.4, 0.4)) <= 0.8


@pytest.mark.slow
def test_constraint_planner_follows_a_gliding_target_until_it_stops():
    # red_box glides at 0.6 m/s until it meets the wall (about t = 4.2 s); replanning goes on while
    # it moves, also after the first plan's end, and the motion is done once it has stopped.
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[2.0, -1.0, 0.0], velocity=[0.0, 0.6]),
        dict(name="wall", type="box", size=[2.0, 0.3, 0.5], pose=[2.0, 1.9, 0.0])]))
    cs = with_implicit_constraints([C("proximity", "base", "red_box")], scene.names)
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=0.5)
    builder.Connect(constant_constraints(builder, cs).get_output_port(), planner.constraints_input)
    diagram = builder.Build()
    simulator = make_simulator(diagram, parts)   # the box already glides: no set_initial_state to write
    ctx = simulator.get_mutable_context()
    status = advance_until_done(simulator, planner, cap_s=20.0)
    pctx = planner.GetMyContextFromRoot(ctx)
    assert status.state == "done" and status.replans >= 2, status
    assert planner.status_output.Eval(pctx) == status and planner.motion_done(pctx)
    st = planner.planner_state(pctx)
    assert all(ok for _, ok, _ in st.history)
    assert ctx.get_time() < 15.0
    plant_ctx = parts.plant.GetMyContextFromRoot(ctx)
    p = parts.plant.GetFrameByName("base").CalcPoseInWorld(plant_ctx).translation()
    box = parts.plant.EvalBodyPoseInWorld(plant_ctx, parts.object_body("red_box")).translation()
    from drake_dcg.geometry import rect_distance
    assert box[1] > 1.0  # it glided up to the wall
    assert rect_distance(p[:2], (box[0], box[1], 0.0), (0.4, 0.4)) <= 0.8


def _planner_diagram(scene_data, spec, replan_period=None):
    scene = parse_scene(scene_data)
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=replan_period)
    from pydrake.systems.primitives import ConstantValueSource
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(spec)))
    builder.Connect(src.get_output_port(), planner.constraints_input)
    diagram = builder.Build()
    return diagram, parts, planner, make_simulator(diagram, parts)


@pytest.mark.slow
def test_a_failed_plan_is_on_the_status_port_with_its_reason():
    # near far_box at the end, yet 3 m from it all along the path: no plan
    data = dict(SCENE, objects=SCENE["objects"] + [dict(name="far_box", type="box", pose=[4.0, 4.0, 0.0])])
    spec = ConstraintSpec.of(with_implicit_constraints([C("proximity", "base", "far_box"),
                                                        C("proximity", "base", "far_box", "path", "inverted", 3.0)],
                                                       ["red_box", "green_box", "far_box"]))
    diagram, parts, planner, simulator = _planner_diagram(data, spec)
    simulator.AdvanceTo(0.1)
    status = planner.status_output.Eval(planner.GetMyContextFromRoot(simulator.get_context()))
    assert status.state == "failed" and status.failed and "far_box" in status.message, status
    assert planner.motion_done(planner.GetMyContextFromRoot(simulator.get_context()))


@pytest.mark.slow
def test_the_planner_follows_stages_and_says_which_is_active():
    cs = with_implicit_constraints([C("proximity", "base", "red_box", stage=1), C("proximity", "base", "green_box", stage=2)],
                                   ["red_box", "green_box"])
    diagram, parts, planner, simulator = _planner_diagram(SCENE, ConstraintSpec.of(cs), replan_period=1.0)
    ctx = simulator.get_mutable_context()
    pctx = planner.GetMyContextFromRoot(ctx)
    stages = []
    status = advance_until_done(simulator, planner, cap_s=25.0, step_s=0.25,
                                on_step=lambda c: stages.append(planner.status(pctx).stage))
    assert status.state == "done" and status.stages == 2, status
    assert stages[0] == 1 and stages[-1] == 2 and sorted(stages) == stages
    ends = planner.stage_end_times(pctx, ctx.get_time())
    plant_ctx = parts.plant.GetMyContextFromRoot(ctx)
    p = parts.plant.GetFrameByName("base").CalcPoseInWorld(plant_ctx).translation()
    from drake_dcg.geometry import rect_distance
    assert len(ends) == 2 and ends[0] < ends[1]
    assert rect_distance(p[:2], (-1.5, -1.0, 0.0), (0.4, 0.4)) <= 0.8


@pytest.mark.slow
def test_a_new_instruction_mid_motion_keeps_the_velocity():
    scene = parse_scene(SCENE)
    diagram, handles = build_language_diagram(scene, StubModel())
    simulator = handles.make_simulator(diagram)
    ctx = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the red box")
    simulator.AdvanceTo(1.0)  # mid-motion toward the red box
    pctx = handles.planner.GetMyContextFromRoot(ctx)
    n = handles.planner.desired_state_output.size() // 2
    before = handles.planner.desired_state_output.Eval(pctx)[n:].copy()
    assert np.linalg.norm(before[:2]) > 0.3
    diagram.GetInputPort("instruction").FixValue(ctx, "go to the green box")
    simulator.AdvanceTo(1.06)
    assert handles.status(ctx).state == "tracking" and handles.planner.planner_state(pctx).plans == 1
    after = handles.planner.desired_state_output.Eval(pctx)[n:]
    # The new plan starts at the measured velocity: no step toward the other box (it was ~1.8 m/s).
    assert np.linalg.norm(after[:2] - before[:2]) < 0.25
