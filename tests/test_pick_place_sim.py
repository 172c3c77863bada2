"""Pick and place simulated in Drake (SPEC 9.8): objects rest still, a friction grasp lifts and
carries a block around an obstacle, the placement and the stack are judged from simulated poses."""
import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_dcg.execution import run_constraints
from drake_dcg.geometry import rect_distance
from drake_dcg.scene.build import build_simulation
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints

TABLE = {"name": "oak_table", "type": "table", "size": [0.6, 0.8, 0.5], "pose": [1.05, 0.0, 0.0]}
BLOCK = {"name": "blue_block", "type": "block", "color": "blue", "pose": [0.9, 0.1, 0.0], "rests_on": "oak_table"}


def scene(*extra):
    return parse_scene({"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-3, 3, -3, 3],
                        "objects": [TABLE, BLOCK, *extra]}, "test.yaml")


def run(s, cs):
    return run_constraints(s, with_implicit_constraints(cs, s.names))


@pytest.mark.slow
def test_objects_rest_still_on_their_supports():
    s = scene({"name": "red_cup", "type": "cup", "pose": [1.1, -0.2, 0.0], "rests_on": "oak_table"},
              {"name": "green_can", "type": "can", "pose": [0.0, 1.2, 0.0]})
    diagram, parts = build_simulation(s)
    sim = Simulator(diagram)
    ctx = parts.plant.GetMyContextFromRoot(sim.get_mutable_context())
    start = {n: parts.plant.EvalBodyPoseInWorld(ctx, parts.object_body(n)).translation().copy()
             for n in parts.object_instances}
    assert start["blue_block"][2] == pytest.approx(0.5)  # on the table's top, not the floor
    sim.AdvanceTo(2.0)
    for n, p0 in start.items():
        moved = np.linalg.norm(parts.plant.EvalBodyPoseInWorld(ctx, parts.object_body(n)).translation() - p0)
        assert moved < 1e-3, f"{n} drifted {moved * 1000:.2f} mm in 2 s untouched"


@pytest.mark.slow
def test_friction_grasp_carries_a_block_around_an_obstacle_onto_a_box():
    box = {"name": "red_box", "type": "box", "size": [0.4, 0.4, 0.4], "pose": [-0.3, 1.5, 0.0]}
    cone = {"name": "orange_cone", "type": "cone", "size": [0.3, 0.3, 0.5], "pose": [0.0, 0.6, 0.0]}
    s = scene(box, cone)
    out = run(s, [Constraint("holding", "gripper", "blue_block", stage=1),
                  Constraint("on", "blue_block", "red_box", stage=2)])
    assert out.exit_code == 0, out.violations
    rec = out.recording
    assert rec.grasp == "friction"
    t1 = rec.stage_ends[0]
    k1 = int(np.argmin(np.abs(rec.t - t1)))
    block = rec.objects_3d["blue_block"]
    # Held at the end of stage 1: lifted off the table, the fingers closed on its 0.05 m width.
    assert block[k1, 2] - 0.025 > 0.5 + 0.03
    assert rec.fingers[k1] == pytest.approx(0.05, abs=0.004)
    assert rec.fingers[0] > 0.07
    # Put down on the box top, released (fingers open), upright.
    assert block[-1, 2] - 0.025 == pytest.approx(0.4, abs=0.01)
    assert abs(block[-1, 0] + 0.3) < 0.2 and abs(block[-1, 1] - 1.5) < 0.2
    assert rec.fingers[-1] > 0.06
    # Nothing else moved, and the robot kept clear of the cone standing on the straight route.
    for n in ("oak_table", "red_box", "orange_cone"):
        assert np.max(np.linalg.norm(rec.objects_3d[n][:, :3] - rec.objects_3d[n][0, :3], axis=1)) < 0.02
    assert min(rec.robot_distance["orange_cone"]) >= 0.02
    carry = next(p for p in out.plan.phases if p.name == "carry")
    a, b = (rec.base[int(np.argmin(np.abs(rec.t - t)))][:2] for t in (carry.t0, carry.t1))
    line = [a + f * (b - a) for f in np.linspace(0, 1, 50)]
    assert min(float(rect_distance(p, cone["pose"], cone["size"][:2])) for p in line) < 0.31  # it was in the way
    doc = out.to_json()
    assert set(doc["trajectory"]["objects_3d"]) == set(s.names) and len(doc["trajectory"]["fingers"]) == len(
        doc["trajectory"]["t"])
    phases = [p["phase"] for p in doc["plan"]["phases"]]
    assert phases[:5] == ["approach", "pre-grasp", "straight-line approach", "close", "lift"]
    assert phases[5:] == ["carry", "pre-place", "descend", "open", "retreat"]


@pytest.mark.slow
def test_a_block_is_stacked_on_another_block():
    red = {"name": "red_block", "type": "block", "color": "red", "pose": [0.9, -0.15, 0.0], "rests_on": "oak_table"}
    s = scene(red)
    out = run(s, [Constraint("on", "blue_block", "red_block")])  # one stage: picks up first, then places
    assert out.exit_code == 0, out.violations
    blue, below = out.recording.objects_3d["blue_block"][-1], out.recording.objects_3d["red_block"][-1]
    assert blue[2] - below[2] == pytest.approx(0.05, abs=0.01)
    assert np.hypot(blue[0] - below[0], blue[1] - below[1]) < 0.0125
    verdicts = {v.constraint.relation: v for v in out.judgement.verdicts}
    assert verdicts["on"].holds and verdicts["on"].margin >= 0


@pytest.mark.slow
def test_a_block_carried_from_a_table_lands_centred_on_a_block_on_the_floor():
    """m_kitchen's "stack the blue block on the yellow block": the centre must land within 0.0125 m
    of the lower block's centre; fingers opening in 0.5 s once dragged it 0.015 m off that top."""
    from pathlib import Path

    from drake_dcg.scene.schema import load_scene

    s = load_scene(Path(__file__).parent / "data" / "cases" / "scenes" / "m_kitchen.yaml")
    out = run(s, [Constraint("holding", "gripper", "blue_block", stage=1),
                  Constraint("on", "blue_block", "yellow_block", stage=2)])
    assert out.exit_code == 0, out.violations
    blue, below = out.recording.objects_3d["blue_block"][-1], out.recording.objects_3d["yellow_block"][-1]
    assert np.hypot(blue[0] - below[0], blue[1] - below[1]) < 0.0125


@pytest.mark.slow
def test_the_diagram_runs_a_pick_and_place_to_done_naming_its_phases():
    from pydrake.systems.framework import DiagramBuilder

    from drake_dcg.scene.build import add_scene_to_builder
    from drake_dcg.systems import ConstraintPlanner, advance_until_done, constant_constraints, make_simulator

    s = scene({"name": "red_cup", "type": "cup", "pose": [1.2, -0.25, 0.0], "rests_on": "oak_table"})
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, s)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=s)
    cs = with_implicit_constraints([Constraint("proximity", "blue_block", "red_cup")], s.names)
    builder.Connect(constant_constraints(builder, cs).get_output_port(), planner.constraints_input)
    diagram = builder.Build()
    sim = make_simulator(diagram, parts)
    pctx = planner.GetMyContextFromRoot(sim.get_mutable_context())
    seen = []

    def on_step(context):
        phase = planner.status(pctx).phase
        if phase and (not seen or seen[-1] != phase):
            seen.append(phase)

    status = advance_until_done(sim, planner, cap_s=40.0, on_step=on_step)
    assert status.state == "done", status.message
    assert seen == ["reaching", "grasping", "carrying", "placing"]
    ctx = parts.plant.GetMyContextFromRoot(sim.get_mutable_context())
    block = parts.plant.EvalBodyPoseInWorld(ctx, parts.object_body("blue_block")).translation()
    cup = parts.plant.EvalBodyPoseInWorld(ctx, parts.object_body("red_cup")).translation()
    assert block[2] == pytest.approx(0.5, abs=0.01)  # back on the table, now beside the cup
    assert np.hypot(*(block[:2] - cup[:2])) <= 0.15 + 0.025 + 0.04


def _pick_to_floor(s):
    return [Constraint("holding", "gripper", "blue_block", stage=1), Constraint("on", "blue_block", "floor", stage=2)]


@pytest.fixture
def weak_fingers(monkeypatch):
    """The mobile manipulator's fingers squeeze with 0.3 N instead of 40 N: friction cannot lift 0.1 kg."""
    import re

    import drake_dcg.scene.build as build
    from drake_dcg.scene.models import robot_sdf_text

    text = robot_sdf_text("mobile_manipulator")
    weak = re.sub(r"(<upper>0.07</upper><velocity>0.1</velocity><effort>)40(</effort>)", r"\g<1>0.3\2", text)
    assert weak.count("<effort>0.3</effort>") == 2
    monkeypatch.setattr(build, "robot_sdf_text", lambda robot: weak if robot == "mobile_manipulator"
                        else robot_sdf_text(robot))


@pytest.mark.slow
def test_a_grasp_knocked_out_of_the_fingers_is_picked_up_again_from_where_it_fell(monkeypatch):
    from pydrake.math import RigidTransform

    import drake_dcg.grasp_retry as retry

    watch = retry.SlipWatch.__call__
    pushed = []

    def push_once(self, t, ctx, source):  # an object pushed out of the grasp while it is lifted
        held = self.result.held_intervals.get("blue_block")
        if not pushed and held and held[1] + 0.8 < t < held[2]:
            body = self.parts.object_body("blue_block")
            X = self.plant.EvalBodyPoseInWorld(ctx, body)
            self.plant.SetFreeBodyPose(ctx, body, RigidTransform(X.translation() + np.array([0.0, -0.12, 0.0])))
            pushed.append(t)
        return watch(self, t, ctx, source)

    monkeypatch.setattr(retry.SlipWatch, "__call__", push_once)
    s = scene()
    out = run(s, _pick_to_floor(s))
    assert pushed
    assert out.exit_code == 0, out.violations
    assert any("slipped" in n for n in out.notes) and any("picked blue_block up again" in n for n in out.notes)
    phases = [p.name for p in out.plan.phases]
    assert phases.count("close") == 2 and phases[-1] == "retreat"
    assert out.recording.objects_3d["blue_block"][-1][2] == pytest.approx(0.025, abs=0.01)  # on the floor


@pytest.mark.slow
def test_a_grasp_too_weak_to_lift_is_retried_once_then_exits_4_naming_what_was_lost(weak_fingers):
    s = scene()
    out = run(s, _pick_to_floor(s))
    assert out.exit_code == 4
    assert "blue_block was lost from the gripper" in out.plan.message
    assert sum("slipped" in n for n in out.notes) == 2 and "retried once" in out.notes[-1]
    assert not out.satisfied


@pytest.mark.slow
def test_the_weld_debugging_option_holds_what_weak_fingers_cannot_and_says_so(weak_fingers):
    s = scene()
    out = run_constraints(s, with_implicit_constraints(_pick_to_floor(s), s.names), grasp="weld")
    assert out.exit_code == 0, out.violations
    assert out.to_json()["grasp"] == "weld"
    assert out.recording.objects_3d["blue_block"][-1][2] == pytest.approx(0.025, abs=0.01)
