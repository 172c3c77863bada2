"""Pick-and-place planning and its pictures without simulating (SPEC 9.8): side and between
placements, which objects a simulation may weld where they stand, the carried object drawn."""
import numpy as np
import pytest

from drake_dcg.execution import run_constraints
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.world import WorldModel

TABLE = {"name": "oak_table", "type": "table", "size": [0.6, 0.8, 0.5], "pose": [1.05, 0.0, 0.0]}
BLOCK = {"name": "blue_block", "type": "block", "color": "blue", "pose": [0.9, 0.1, 0.0], "rests_on": "oak_table"}
CUP = {"name": "red_cup", "type": "cup", "color": "red", "pose": [1.1, -0.2, 0.0], "rests_on": "oak_table"}
CAN = {"name": "green_can", "type": "can", "color": "green", "pose": [0.95, -0.25, 0.0], "rests_on": "oak_table"}


def scene(*extra):
    return parse_scene({"robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-3, 3, -3, 3],
                        "objects": [TABLE, BLOCK, CUP, CAN, *extra]}, "test.yaml")


def planned(s, cs):
    return run_constraints(s, with_implicit_constraints(cs, s.names), simulate_motion=False)


@pytest.mark.slow
@pytest.mark.parametrize("side, frame", [("right", "viewer"), ("left", "viewer")])
def test_a_held_object_is_put_beside_another_on_the_asked_side(side, frame):
    from drake_dcg.place_regions import side_axes
    from drake_dcg.world import WorldModel

    s = scene()
    out = planned(s, [Constraint("holding", "gripper", "blue_block", stage=1),
                      Constraint("proximity", "blue_block", "red_cup", stage=2),
                      Constraint("side", "blue_block", "red_cup", "terminal", "active", None, 2, side=side, frame=frame)])
    assert out.exit_code == 0, out.violations
    x, y, _, z, surface = out.plan.placements["blue_block"]
    assert surface == "oak_table" and z == pytest.approx(0.5)
    cup = WorldModel.from_scene(s).object("red_cup")
    assert float(side_axes(cup, side, frame, (0.0, 0.0)).margin(np.array([x, y]))) > 0  # on that side of the cup
    judged = {v.constraint.relation: v for v in out.judgement.verdicts if not v.constraint.is_implicit_collision}
    assert judged["side"].holds and judged["proximity"].holds


@pytest.mark.slow
def test_a_held_object_is_put_between_two_others():
    s = scene()
    out = planned(s, [Constraint("holding", "gripper", "blue_block", stage=1),
                      Constraint("between", "blue_block", "red_cup", "terminal", "active", None, 2,
                                 child2="green_can")])
    assert out.exit_code == 0, out.violations
    verdict = next(v for v in out.judgement.verdicts if v.constraint.relation == "between")
    assert verdict.holds and verdict.margin > 0


def test_the_judge_reads_a_side_placement_from_the_object_poses():
    from drake_dcg.execution import Recording, judge

    s = scene()
    c = Constraint("side", "blue_block", "red_cup", "terminal", "active", None, None, side="right", frame="viewer")
    t = np.array([0.0, 1.0, 2.0, 3.0])
    names = [o.name for o in s.objects]

    def rec(block_xy):
        pose0 = {o.name: [o.pose[0], o.pose[1], o.z + o.size[2] / 2, 0.0, 0.0, o.pose[2]] for o in s.objects}
        track = {n: np.array([p] * 4) for n, p in pose0.items()}
        track["blue_block"] = np.array([pose0["blue_block"]] + [[*block_xy, 0.525, 0.0, 0.0, 0.0]] * 3)
        return Recording(t=t, base=np.zeros((4, 3)), gripper=np.array([[0.0, 0.0, 1.0]] * 4),
                         objects={n: track[n][:, [0, 1, 5]] for n in names}, objects_3d=track)

    right = judge(rec((1.1, -0.32)), [c], s)   # seen from the start (0, 0), right of the cup is -y
    left = judge(rec((1.1, -0.08)), [c], s)
    assert right.verdicts[0].holds and not left.verdicts[0].holds


@pytest.mark.slow
def test_only_objects_nothing_comes_near_are_welded_in_the_simulation():
    from drake_dcg.planning import manipulation
    from drake_dcg.sim_anchoring import untouched_objects

    far = {"name": "green_box", "type": "box", "color": "green", "size": [0.4, 0.4, 0.4], "pose": [-2.0, -2.0, 0.0]}
    chair = {"name": "black_chair", "type": "chair", "color": "black", "size": [0.5, 0.5, 0.9], "pose": [0.3, -1.2, 0.0]}
    s = scene(far, chair)
    cs = [Constraint("holding", "gripper", "blue_block", stage=1), Constraint("on", "blue_block", "floor", stage=2)]
    result = manipulation.ManipulationPlanner(s).plan(manipulation.steps_from_constraints(cs, s))
    anchored = untouched_objects(s, result, with_implicit_constraints(cs, s.names))
    assert "green_box" in anchored
    assert not {"blue_block", "oak_table"} & anchored  # what is moved, and where it rested, stay free


def test_the_plot_draws_the_carried_object_and_the_surface_it_was_put_on():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drake_dcg.viz_carry import carried_objects, draw_carried
    from drake_dcg.world import WorldModel

    box = {"name": "red_box", "type": "box", "color": "red", "size": [0.4, 0.4, 0.4], "pose": [-0.3, 1.5, 0.0]}
    s = scene(box)
    still = {o.name: [[o.pose[0], o.pose[1], o.z + o.size[2] / 2, 0, 0, o.pose[2]]] * 3 for o in s.objects}
    still["blue_block"] = [[0.9, 0.1, 0.525, 0, 0, 0], [0.3, 0.8, 0.8, 0, 0, 0], [-0.3, 1.45, 0.425, 0, 0, 0]]
    traj = {"t": [0, 1, 2], "objects_3d": still}
    assert set(carried_objects(traj)) == {"blue_block"}
    fig, ax = plt.subplots()
    handles = draw_carried(ax, WorldModel.from_scene(s), traj)
    assert [h.get_label() for h in handles] == ["blue_block carried (o start, * end, put on red_box)"]
    assert any(t.get_text() == "blue_block put on red_box" for t in ax.texts)
    plt.close(fig)


@pytest.mark.slow
def test_a_pick_and_place_keeps_away_from_what_the_stage_says_to_avoid():
    """SPEC 9.6 with 9.8: "take the block to the box without going near the cone" plans every base
    point of both stages at least the stated distance from the cone, which stands on the direct
    route; the same stages without the keep-away drive closer."""
    from drake_dcg.planning import manipulation

    box = {"name": "red_box", "type": "box", "color": "red", "size": [0.4, 0.4, 0.4], "pose": [-0.3, 1.5, 0.0]}
    cone = {"name": "orange_cone", "type": "cone", "size": [0.3, 0.3, 0.5], "pose": [0.0, 0.6, 0.0]}
    s = scene(box, cone)
    move = [Constraint("holding", "gripper", "blue_block", stage=1), Constraint("on", "blue_block", "red_box", stage=2)]
    keep = [Constraint("proximity", "base", "orange_cone", "path", "inverted", 0.3, k) for k in (1, 2)]
    cone_obj = next(o for o in WorldModel.from_scene(s).objects if o.name == "orange_cone")

    def closest(out):
        ix, iy = out.plan.joint_names.index("base_x"), out.plan.joint_names.index("base_y")
        return min(cone_obj.footprint_distance(q[[ix, iy]]) for q in out.plan.q)

    kept = planned(s, move + keep)
    assert kept.exit_code == 0, kept.violations
    assert closest(kept) >= 0.3
    judged = [v for v in kept.judgement.verdicts if v.constraint.relation == "proximity"]
    assert len(judged) == 2 and all(v.holds for v in judged)
    assert manipulation.steps_from_constraints(with_implicit_constraints(move + keep, s.names), s)[0].keep
    assert closest(planned(s, move)) < 0.3  # without it the route passes nearer


@pytest.mark.slow
def test_after_a_side_grasp_put_on_a_shelf_the_arm_folds_and_the_base_drives_on():
    """m_kitchen's "put the green can on the shelf then go park by the red box": a base ahead of the
    gripper along its side approach made the arm wrap round the can, and no fold back past it was
    clear ("the arm cannot tuck"); bases behind the gripper are tried first."""
    from pathlib import Path

    from drake_dcg.scene.schema import load_scene

    s = load_scene(Path(__file__).parent / "data" / "cases" / "scenes" / "m_kitchen.yaml")
    out = planned(s, [Constraint("holding", "gripper", "green_can", stage=1),
                      Constraint("on", "green_can", "black_shelf", stage=2),
                      Constraint("proximity", "base", "red_box", stage=3)])
    assert out.exit_code == 0, out.violations
    assert out.plan.placements["green_can"][4] == "black_shelf"
    assert all(v.holds for v in out.judgement.verdicts if not v.constraint.is_implicit_collision)


def test_a_pick_the_keep_away_makes_impossible_says_so():
    """Picking the block off the table "without going near the table" (0.6 m) leaves no base that
    reaches it; the exit-3 message names the keep-away as the reason, not only the missing base."""
    s = scene()
    out = planned(s, [Constraint("holding", "gripper", "blue_block"),
                      Constraint("proximity", "base", "oak_table", "path", "inverted", 0.6)])
    assert out.exit_code == 3
    assert "came too near oak_table, which the instruction keeps away from" in out.violations[0]
