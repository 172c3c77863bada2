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
from drake_dcg.systems import (ConstraintPlanner, ConstraintSpec, LanguageGrounder, build_language_diagram,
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
def test_constraint_planner_replans_for_a_gliding_target():
    scene = parse_scene(dict(robot="mobile_manipulator", objects=[
        dict(name="red_box", type="box", pose=[2.0, -1.0, 0.0], velocity=[0.0, 0.6])]))
    cs = with_implicit_constraints([C("proximity", "base", "red_box")], scene.names)
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=0.5)
    builder.Connect(constant_constraints(builder, cs).get_output_port(), planner.constraints_input)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ctx = simulator.get_mutable_context()
    set_initial_state(parts, ctx)
    simulator.AdvanceTo(0.1)
    pctx = planner.GetMyContextFromRoot(ctx)
    end = planner.plan_end_time(pctx)
    assert end is not None
    while True:
        end = planner.plan_end_time(pctx)
        if ctx.get_time() >= end + 0.5:
            break
        simulator.AdvanceTo(min(ctx.get_time() + 0.5, end + 0.5))
    st = planner.planner_state(pctx)
    assert st.plans >= 2 and all(ok for _, ok, _ in st.history)
    plant_ctx = parts.plant.GetMyContextFromRoot(ctx)
    p = parts.plant.GetFrameByName("base").CalcPoseInWorld(plant_ctx).translation()
    box = parts.plant.EvalBodyPoseInWorld(plant_ctx, parts.object_body("red_box")).translation()
    from drake_dcg.geometry import rect_distance
    assert box[1] > -1.0 + 0.5 * ctx.get_time()  # it glided (0.6 m/s)
    assert rect_distance(p[:2], (box[0], box[1], 0.0), (0.4, 0.4)) <= 0.8
