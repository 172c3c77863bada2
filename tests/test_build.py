"""Object models, the welded planning plant and the simulation diagram."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pydrake.geometry import Box, Cylinder, Sphere
from pydrake.math import RollPitchYaw
from pydrake.multibody.inverse_kinematics import MinimumDistanceLowerBoundConstraint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_dcg.resources import default_scene_path, find_resource
from drake_dcg.scene.build import (OBJECTS_INSTANCE, BuildError, GROUND_NAME, actuated_joint_names,
                                   add_scene_to_builder, build_planning_plant, build_simulation, hold_robot_still,
                                   object_transform, robot_default_state, set_initial_state)
from drake_dcg.scene.models import ModelError, OBJECT_MASS_RANGE, nominal_positions, object_sdf
from drake_dcg.scene.schema import ObjectSpec, load_scene, parse_scene
from drake_dcg.world import WorldModel


@pytest.fixture(scope="module")
def default_scene():
    return load_scene(default_scene_path())


# -- object models ----------------------------------------------------------------


def _spec(name="red_box", otype="box", color="red", size=(0.4, 0.4, 0.4), pose=(1.0, 2.0, 0.3), velocity=(0.0, 0.0)):
    return ObjectSpec(name, otype, color, size, pose, velocity)


def _single_object_plant(obj):
    pp = build_planning_plant("mobile_manipulator", [obj], (-3.0, -3.0, 0.0))
    body = pp.object_body(obj.name)
    inspector = pp.scene_graph.model_inspector()
    return pp, body, inspector


def test_object_sdf_names_shapes_and_cache():
    text = object_sdf(_spec())
    assert '<model name="red_box">' in text and '<link name="red_box">' in text
    other = object_sdf(_spec(name="red_box_2", pose=(3.0, 3.0, 0.0)))
    assert other == text.replace("red_box", "red_box_2")  # one cached template per (type, size, colour)
    assert object_sdf(_spec(velocity=(0.3, 0.0))) != text  # moving objects are frictionless
    with pytest.raises(ModelError, match="object 'x': unknown type 'robot'"):
        object_sdf(_spec(name="x", otype="robot"))
    with pytest.raises(ModelError, match="unknown colour 'pink'"):
        object_sdf(_spec(color="pink"))


@pytest.mark.parametrize("otype,size,shape,n_geometries", [
    ("box", (0.6, 0.5, 0.5), Box, 1),
    ("barrel", (0.6, 0.6, 0.9), Cylinder, 1),
    ("ball", (0.3, 0.3, 0.3), Sphere, 1),
    ("table", (0.7, 1.2, 0.75), Box, 5),
])
def test_object_geometry_rests_on_ground(otype, size, shape, n_geometries):
    obj = _spec(name="thing", otype=otype, color="blue", size=size, pose=(1.0, 2.0, 0.5))
    pp, body, inspector = _single_object_plant(obj)
    geometries = pp.plant.GetCollisionGeometriesForBody(body)
    assert len(geometries) == n_geometries
    assert all(isinstance(inspector.GetShape(g), shape) for g in geometries)
    # Lowest and highest points of the object sit at z = 0 and z = height.
    context = pp.plant_context
    X_WB = pp.plant.EvalBodyPoseInWorld(context, body)
    np.testing.assert_allclose(X_WB.translation(), [1.0, 2.0, 0.0], atol=1e-12)
    assert abs(RollPitchYaw(X_WB.rotation()).yaw_angle() - 0.5) < 1e-12
    zs = []
    for g in geometries:
        s, z = inspector.GetShape(g), inspector.GetPoseInFrame(g).translation()[2]
        half = {Box: lambda b: b.height() / 2, Cylinder: lambda c: c.length() / 2, Sphere: lambda p: p.radius()}[shape](s)
        zs += [z - half, z + half]
    assert abs(min(zs)) < 1e-9
    top = size[2] if otype != "ball" else min(size)
    assert abs(max(zs) - top) < 1e-9
    mass = body.default_mass()
    assert OBJECT_MASS_RANGE[0] <= mass <= OBJECT_MASS_RANGE[1]
    # Colour from the lexicon, readable from the illustration properties.
    visual = pp.plant.GetVisualGeometriesForBody(body)[0]
    rgba = inspector.GetIllustrationProperties(visual).GetProperty("phong", "diffuse")
    np.testing.assert_allclose([rgba.r(), rgba.g(), rgba.b()], [0.10, 0.30, 0.85], atol=1e-6)


def test_friction_static_and_moving():
    for velocity, mu in (((0.0, 0.0), 0.5), ((0.0, 0.4), 0.0)):
        obj = _spec(velocity=velocity)
        builder = DiagramBuilder()
        scene = parse_scene({"objects": [obj.to_dict()]})
        parts = add_scene_to_builder(builder, scene)
        inspector = parts.scene_graph.model_inspector()
        g = parts.plant.GetCollisionGeometriesForBody(parts.object_body("red_box"))[0]
        friction = inspector.GetProximityProperties(g).GetProperty("material", "coulomb_friction")
        assert friction.dynamic_friction() == pytest.approx(mu)


# -- planning plant ----------------------------------------------------------------


def test_planning_plant_welds_objects(default_scene):
    pp = build_planning_plant(default_scene.robot, default_scene.objects, (0.5, -0.3, 0.4))
    plant = pp.plant
    assert set(pp.object_instances) == set(default_scene.names)
    assert plant.num_positions() == plant.num_positions(pp.robot_instance)  # objects are welded
    for o in default_scene.objects:
        instance = pp.object_instances[o.name]
        assert plant.GetModelInstanceName(instance) == OBJECTS_INSTANCE  # one instance: Build cost (module doc)
        X = plant.EvalBodyPoseInWorld(pp.plant_context, plant.GetBodyByName(o.name, instance))
        assert X.IsNearlyEqualTo(object_transform(o.pose), 1e-12)
    q = plant.GetPositions(pp.plant_context, pp.robot_instance)
    np.testing.assert_allclose(q[:3], [0.5, -0.3, 0.4])
    for name, value in nominal_positions(default_scene.robot).items():
        assert plant.GetJointByName(name, pp.robot_instance).GetOnePosition(pp.plant_context) == pytest.approx(value)


def test_planning_plant_accepts_world_objects(default_scene):
    world = WorldModel.from_scene(default_scene)
    pp = build_planning_plant("youbot", world.objects)
    assert set(pp.object_instances) == set(world.names)
    assert pp.plant.GetModelInstanceName(pp.robot_instance) == "youbot"


def test_planning_collision_filters(default_scene):
    pp = build_planning_plant(default_scene.robot, default_scene.objects)
    inspector = pp.scene_graph.model_inspector()
    ground = pp.ground_geometry
    assert inspector.GetName(ground) == GROUND_NAME
    candidates = {frozenset(pair) for pair in inspector.GetCollisionCandidates()}
    base_link = pp.plant.GetBodyByName("base_link", pp.robot_instance)
    palm = pp.plant.GetBodyByName("gripper_palm", pp.robot_instance)
    chassis = pp.plant.GetCollisionGeometriesForBody(base_link)[0]
    assert frozenset((ground, chassis)) not in candidates  # base rests on the ground by design
    assert frozenset((ground, pp.plant.GetCollisionGeometriesForBody(palm)[0])) in candidates  # arm stays above it
    for name in default_scene.names:
        for g in pp.object_geometries(name):
            assert frozenset((ground, g)) not in candidates
            assert frozenset((chassis, g)) in candidates
    # A minimum-distance bound over the whole plant holds at the start.
    constraint = MinimumDistanceLowerBoundConstraint(pp.plant, 0.01, pp.plant_context)
    assert constraint.CheckSatisfied(pp.plant.GetPositions(pp.plant_context))


def test_planning_plant_rejects_duplicate_names():
    with pytest.raises(BuildError, match="object 'red_box'"):
        build_planning_plant("mobile_manipulator", [_spec(), _spec(pose=(3.0, 3.0, 0.0))])
    with pytest.raises(BuildError, match="object 'youbot'"):
        build_planning_plant("youbot", [_spec(name="youbot")])


# -- simulation -------------------------------------------------------------------


def _gripper(plant, context, instance):
    return plant.CalcRelativeTransform(context, plant.world_frame(),
                                       plant.GetFrameByName("gripper", instance)).translation()


def test_default_scene_simulation(default_scene):
    """2 s: the robot holds still, a moving object glides at its velocity, static ones stay."""
    velocity = (0.5, 0.0)
    objects = [dataclasses.replace(o, velocity=velocity) if o.name == "green_box" else o
               for o in default_scene.objects]
    scene = default_scene.with_objects(objects)
    diagram, parts = build_simulation(scene)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    set_initial_state(parts, context)
    plant = parts.plant
    plant_context = plant.GetMyContextFromRoot(context)
    q0 = plant.GetPositions(plant_context, parts.robot_instance).copy()
    g0 = _gripper(plant, plant_context, parts.robot_instance)
    simulator.AdvanceTo(2.0)
    q1 = plant.GetPositions(plant_context, parts.robot_instance)
    assert np.abs(q1[:3] - q0[:3]).max() < 0.005
    assert np.linalg.norm(_gripper(plant, plant_context, parts.robot_instance) - g0) < 0.02
    world = WorldModel.from_plant_context(plant, plant_context, scene)
    for o in scene.objects:
        moved = world.object(o.name)
        X = plant.EvalBodyPoseInWorld(plant_context, parts.object_body(o.name))
        np.testing.assert_allclose(moved.pose[:2], X.translation()[:2], atol=1e-9)
        expected = np.array(o.pose[:2]) + 2.0 * np.array(o.velocity)
        glide = 2.0 * np.linalg.norm(o.velocity)
        assert np.linalg.norm(np.array(moved.pose[:2]) - expected) <= max(0.1 * glide, 0.005), o.name
        assert abs(moved.pose[2] - o.pose[2]) < 0.01, o.name
    assert world.object("green_box").velocity[0] == pytest.approx(0.5, abs=0.05)
    np.testing.assert_allclose(world.robot_pose, q1[:3], atol=1e-9)
    np.testing.assert_allclose(world.gripper_position, _gripper(plant, plant_context, parts.robot_instance))
    assert "gripper_palm" in world.body_poses


def test_gravity_compensation_holds_the_arm(default_scene):
    """With the robot's weight left on, the PD joints sag; compensated (its gravity off) the arm stays within 1 mm."""
    scene = default_scene.with_objects([])
    drift = {}
    for compensate in (True, False):
        builder = DiagramBuilder()
        parts = add_scene_to_builder(builder, scene, gravity_compensation=compensate)
        hold_robot_still(builder, parts)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        plant_context = parts.plant.GetMyContextFromRoot(simulator.get_context())
        g0 = _gripper(parts.plant, plant_context, parts.robot_instance)
        simulator.AdvanceTo(1.0)
        drift[compensate] = np.linalg.norm(_gripper(parts.plant, plant_context, parts.robot_instance) - g0)
        assert parts.gravity_compensation == compensate
        assert parts.plant.is_gravity_enabled(parts.robot_instance) != compensate
    assert drift[True] < 1e-3
    assert drift[False] > 3 * drift[True] + 1e-3


def test_pushed_static_object_stops():
    """The base drives into a static box: the box moves with the push, then stays put."""
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    scene = parse_scene({"objects": [{"name": "box", "type": "box", "pose": [0.85, 0.0, 0.0]}]})
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    x0 = robot_default_state(parts.plant, parts.robot_instance)
    n = len(x0) // 2
    assert actuated_joint_names(parts.plant, parts.robot_instance)[:3] == ["base_x", "base_y", "base_yaw"]
    q1 = x0[:n].copy()
    q1[0] = 0.6
    traj = PiecewisePolynomial.CubicShapePreserving([0.0, 1.5, 3.0], np.column_stack([x0[:n], q1, q1]), True)
    source = builder.AddSystem(TrajectorySource(traj, output_derivative_order=1))
    builder.Connect(source.get_output_port(), parts.desired_state_input_port)
    simulator = Simulator(builder.Build())
    plant_context = parts.plant.GetMyContextFromRoot(simulator.get_context())
    box = parts.object_body("box")
    simulator.AdvanceTo(2.0)
    x_after_push = parts.plant.EvalBodyPoseInWorld(plant_context, box).translation()[0]
    simulator.AdvanceTo(3.0)
    x_end = parts.plant.EvalBodyPoseInWorld(plant_context, box).translation()[0]
    assert x_after_push > 1.0  # pushed by about 0.25 m (base front 0.3 m ahead of its origin)
    assert abs(x_end - x_after_push) < 0.005


@pytest.mark.parametrize("name", ["default", "kitchen", "yard", "living", "moving"])
def test_shipped_scenes_build(name):
    scene = load_scene(find_resource(f"scenes/{name}.yaml"))
    pp = build_planning_plant(scene.robot, scene.objects, scene.robot_pose)
    constraint = MinimumDistanceLowerBoundConstraint(pp.plant, 0.01, pp.plant_context)
    assert constraint.CheckSatisfied(pp.plant.GetPositions(pp.plant_context)), name
    diagram, parts = build_simulation(scene)
    assert set(parts.object_instances) == set(scene.names)
    n_moving = sum(o.moving for o in scene.objects)
    assert len(parts.moving) == n_moving
    if name == "moving":
        assert n_moving == 1


@pytest.mark.parametrize("robot", ["mobile_manipulator", "youbot"])
def test_robot_tracks_a_desired_trajectory(robot):
    """The PD joints (desired-state port, actuator order) follow a base + arm motion within 2 cm."""
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    scene = parse_scene({"robot": robot, "objects": []})
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    x0 = robot_default_state(parts.plant, parts.robot_instance)
    n = len(x0) // 2
    names = actuated_joint_names(parts.plant, parts.robot_instance)
    q1 = x0[:n].copy()
    q1[:3] = (1.2, 0.5, 1.0)
    q1[names.index("arm_joint_1")] += 0.5
    traj = PiecewisePolynomial.CubicShapePreserving([0.0, 2.5, 3.0], np.column_stack([x0[:n], q1, q1]), True)
    source = builder.AddSystem(TrajectorySource(traj, output_derivative_order=1))
    builder.Connect(source.get_output_port(), parts.desired_state_input_port)
    simulator = Simulator(builder.Build())
    plant_context = parts.plant.GetMyContextFromRoot(simulator.get_context())
    worst = np.zeros(n)
    for t in np.arange(0.1, 3.0 + 1e-9, 0.1):
        simulator.AdvanceTo(t)
        q = parts.plant.GetPositions(plant_context, parts.robot_instance)
        worst = np.maximum(worst, np.abs(q - traj.value(t)[:, 0]))
    assert worst.max() < 0.02, dict(zip(names, worst))
