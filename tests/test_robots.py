"""The robot SDFs meet SPEC section 2: structure, frames, limits, footprint, reach."""
from __future__ import annotations

import numpy as np
import pytest
from pydrake.geometry import Box, Cylinder
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import Solve

from drake_dcg.resources import register_package
from drake_dcg.scene.build import base_bodies, build_planning_plant
from drake_dcg.scene.models import (BASE_JOINTS, ModelError, nominal_positions, robot_sdf_path, robot_sdf_text,
                                    robot_sdf_url)
from drake_dcg.scene.schema import ROBOT_FOOTPRINTS, ROBOTS, ObjectSpec

ROBOT_LIMITS = {"mobile_manipulator": (1.0, 1.5), "youbot": (1.0, 1.5)}  # SPEC: at most 1.0 m/s, 1.5 rad/s


def _load(robot: str):
    """Parse through the package URL, as a user would, into a finalized plant."""
    plant = MultibodyPlant(0.0)
    from pydrake.geometry import SceneGraph

    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    parser = Parser(plant)
    register_package(parser.package_map())
    (instance,) = parser.AddModels(url=robot_sdf_url(robot))
    plant.Finalize()
    return plant, scene_graph, instance


@pytest.fixture(scope="module", params=ROBOTS)
def loaded(request):
    return (request.param, *_load(request.param))


def test_model_names_and_files():
    for robot in ROBOTS:
        assert robot_sdf_path(robot).is_file()
        assert f'<model name="{robot}">' in robot_sdf_text(robot)
        assert robot_sdf_url(robot) == f"package://drake_dcg/robots/{robot}.sdf"
    with pytest.raises(ModelError, match="robot 'r2d2'"):
        robot_sdf_path("r2d2")


def test_body_count_and_instance_name(loaded):
    robot, plant, _, instance = loaded
    assert plant.GetModelInstanceName(instance) == robot
    n_bodies = len(plant.GetBodyIndices(instance))
    assert n_bodies >= (15 if robot == "mobile_manipulator" else 10)


def test_base_joints_are_holonomic(loaded):
    _, plant, _, instance = loaded
    x, y, yaw = (plant.GetJointByName(n, instance) for n in BASE_JOINTS)
    assert (x.type_name(), y.type_name(), yaw.type_name()) == ("prismatic", "prismatic", "revolute")
    assert x.parent_body().index() == plant.world_body().index()
    np.testing.assert_allclose(x.translation_axis(), [1, 0, 0])
    np.testing.assert_allclose(y.translation_axis(), [0, 1, 0])
    np.testing.assert_allclose(yaw.revolute_axis(), [0, 0, 1])
    # The base joints move the `base` frame exactly in x, y and yaw.
    context = plant.CreateDefaultContext()
    x.set_translation(context, 1.5)
    y.set_translation(context, -0.5)
    yaw.set_angle(context, 0.7)
    X_WB = plant.CalcRelativeTransform(context, plant.world_frame(), plant.GetFrameByName("base", instance))
    np.testing.assert_allclose(X_WB.translation(), [1.5, -0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(X_WB.rotation().matrix()[:2, 0], [np.cos(0.7), np.sin(0.7)], atol=1e-12)


def test_frames_exist(loaded):
    _, plant, _, instance = loaded
    base = plant.GetFrameByName("base", instance)
    gripper = plant.GetFrameByName("gripper", instance)
    context = plant.CreateDefaultContext()
    # The gripper origin lies between the fingertips: midway between the fingers in y.
    left = plant.GetBodyByName("finger_left", instance).body_frame()
    right = plant.GetBodyByName("finger_right", instance).body_frame()
    p_GL = plant.CalcRelativeTransform(context, gripper, left).translation()
    p_GR = plant.CalcRelativeTransform(context, gripper, right).translation()
    assert abs(p_GL[1] + p_GR[1]) < 1e-9 and p_GL[2] < 0 and p_GR[2] < 0
    assert base.body().name() == "base_link"


def test_limits_actuators_and_gains(loaded):
    robot, plant, _, instance = loaded
    max_speed, max_turn = ROBOT_LIMITS[robot]
    actuated = {plant.get_joint_actuator(i).joint().name(): plant.get_joint_actuator(i)
                for i in plant.GetJointActuatorIndices(instance)}
    movable = [plant.get_joint(j) for j in plant.GetJointIndices(instance) if plant.get_joint(j).num_velocities() == 1]
    assert {j.name() for j in movable} == set(actuated)
    for joint in movable:
        actuator = actuated[joint.name()]
        assert actuator.has_controller(), joint.name()
        assert actuator.effort_limit() < np.inf, joint.name()
        assert np.all(np.isfinite(joint.position_lower_limits())) and np.all(np.isfinite(joint.position_upper_limits()))
        assert 0 < joint.velocity_upper_limits()[0] < np.inf, joint.name()
    assert plant.GetJointByName("base_x", instance).velocity_upper_limits()[0] <= max_speed
    assert plant.GetJointByName("base_y", instance).velocity_upper_limits()[0] <= max_speed
    assert plant.GetJointByName("base_yaw", instance).velocity_upper_limits()[0] <= max_turn
    arm_revolute = [j for j in movable if j.type_name() == "revolute" and j.name() != "base_yaw"]
    assert len(arm_revolute) >= 5
    fingers = [j for j in movable if j.name().startswith("finger_")]
    assert len(fingers) == 2 and all(j.type_name() == "prismatic" for j in fingers)
    for name, q in nominal_positions(robot).items():
        joint = plant.GetJointByName(name, instance)
        assert joint.position_lower_limits()[0] <= q <= joint.position_upper_limits()[0], name


def _corners_in_base(plant, inspector, instance, geometry_id):
    """Corners of a box/cylinder's bounding box, in the base frame (q = 0)."""
    shape = inspector.GetShape(geometry_id)
    if isinstance(shape, Box):
        half = np.array([shape.width(), shape.depth(), shape.height()]) / 2
    elif isinstance(shape, Cylinder):
        half = np.array([shape.radius(), shape.radius(), shape.length() / 2])
    else:
        raise AssertionError(f"unexpected shape {shape}")
    context = plant.CreateDefaultContext()
    body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
    X_BaseBody = plant.CalcRelativeTransform(context, plant.GetFrameByName("base", instance), body.body_frame())
    X = X_BaseBody @ inspector.GetPoseInFrame(geometry_id)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return (X.rotation().matrix() @ (signs * half).T).T + X.translation()


def test_base_footprint(loaded):
    robot, plant, scene_graph, instance = loaded
    inspector = scene_graph.model_inspector()
    fx, fy = ROBOT_FOOTPRINTS[robot]
    xs, ys = [], []
    for body in base_bodies(plant, instance):
        for gid in plant.GetCollisionGeometriesForBody(body):
            corners = _corners_in_base(plant, inspector, instance, gid)
            xs += list(corners[:, 0])
            ys += list(corners[:, 1])
            assert corners[:, 2].min() >= 0.0, "base geometry below the ground"
    assert max(np.abs(xs)) <= fx / 2 + 1e-6 and max(np.abs(ys)) <= fy / 2 + 1e-6
    if robot == "mobile_manipulator":
        chassis = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("base_link", instance))[0]
        corners = _corners_in_base(plant, inspector, instance, chassis)
        assert corners[:, 0].min() <= -0.25 and corners[:, 0].max() >= 0.25  # contains the 0.25 m disc
        assert corners[:, 1].min() <= -0.25 and corners[:, 1].max() >= 0.25


def test_nominal_posture_is_collision_free():
    for robot in ROBOTS:
        pp = build_planning_plant(robot, [], (0.0, 0.0, 0.0))
        query = pp.scene_graph.get_query_output_port().Eval(pp.scene_graph.GetMyContextFromRoot(pp.context))
        distances = [d.distance for d in query.ComputeSignedDistancePairwiseClosestPoints(0.05)]
        assert not distances or min(distances) > 0.01, robot


# Gripper targets of SPEC section 2: (object, target point for the gripper origin).
REACH = {
    "hammer_on_floor": (ObjectSpec("hammer", "hammer", "red", (0.35, 0.1, 0.05), (1.5, 0.3, 0.4)), (1.5, 0.3, 0.08)),
    "box_top": (ObjectSpec("box", "box", "red", (0.4, 0.4, 0.4), (1.5, 0.0, 0.0)), (1.5, 0.0, 0.43)),
    "box_side": (ObjectSpec("box", "box", "red", (0.4, 0.4, 0.4), (1.5, 0.0, 0.0)), (1.26, 0.0, 0.2)),
    "table_top": (ObjectSpec("table", "table", "black", (0.7, 1.2, 0.75), (1.5, 0.0, 0.0)), (1.3, 0.0, 0.78)),
}
REACHABLE = [("mobile_manipulator", k) for k in REACH] + [("youbot", k) for k in ("hammer_on_floor", "box_top",
                                                                                    "box_side")]


def _reach(robot: str, case: str):
    obj, target = REACH[case]
    pp = build_planning_plant(robot, [obj], (0.0, 0.0, 0.0))
    plant = pp.plant
    ik = InverseKinematics(plant, pp.plant_context)
    gripper = plant.GetFrameByName("gripper", pp.robot_instance)
    tol = 0.02
    ik.AddPositionConstraint(gripper, np.zeros(3), plant.world_frame(), np.array(target) - tol,
                             np.array(target) + tol)
    ik.AddMinimumDistanceLowerBoundConstraint(0.005, 0.05)
    prog = ik.prog()
    q0 = plant.GetPositions(pp.plant_context)
    prog.AddQuadraticErrorCost(0.1 * np.eye(len(q0)), q0, ik.q())
    seed = q0.copy()
    seed[:2] = (target[0] - 0.6, target[1])
    prog.SetInitialGuess(ik.q(), seed)
    result = Solve(prog)
    # SNOPT sometimes reports failure on a feasible answer: judge by the constraints (DRAKE_NOTES).
    return pp, result, prog, ik


@pytest.mark.parametrize("robot,case", REACHABLE)
def test_gripper_reaches(robot, case):
    pp, result, prog, ik = _reach(robot, case)
    assert not result.GetInfeasibleConstraintNames(prog, 1e-4), (robot, case)
    q = result.GetSolution(ik.q())
    pp.plant.SetPositions(pp.plant_context, q)
    p_WG = pp.plant.CalcRelativeTransform(pp.plant_context, pp.plant.world_frame(),
                                          pp.plant.GetFrameByName("gripper", pp.robot_instance)).translation()
    assert np.linalg.norm(p_WG - REACH[case][1]) <= 0.035


def test_youbot_cannot_reach_a_table_top():
    """Documented limit: the youbot's highest gripper point (arm straight up) is below a 0.75 m table top
    plus the 3 cm the reach tests aim above it, so `table_top` is not among its reachable targets."""
    pp = build_planning_plant("youbot", [], (0.0, 0.0, 0.0))
    plant, context = pp.plant, pp.plant_context
    for name in ("arm_joint_2", "arm_joint_3", "arm_joint_4"):
        plant.GetJointByName(name, pp.robot_instance).set_angle(context, 0.0)
    p_WG = plant.CalcRelativeTransform(context, plant.world_frame(),
                                       plant.GetFrameByName("gripper", pp.robot_instance)).translation()
    assert 0.70 < p_WG[2] < REACH["table_top"][1][2] - 0.02
    assert abs(p_WG[0]) < 0.3  # and only straight above the arm's base, inside the footprint
