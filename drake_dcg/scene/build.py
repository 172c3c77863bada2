"""Drake diagrams for a scene: a welded plant for planning, a free one for simulation.

Planning (`build_planning_plant`): a continuous plant with the robot's base
joints free and every object WELDED at its planar pose, rebuilt whenever the
objects move (about 13 ms for five objects from cached SDF strings;
benchmarks/bench_build.py) and reused while they do not (the last few plants
are kept, keyed by robot, start pose and object poses: the attempts, replans
and the `--no-sim` recording of one large scene share one Build). A ground box is present so
the arm cannot go through the floor, but its collisions with the robot base
(and with the objects) are filtered: a minimum-distance bound covers every
pair the plant can collide, and those pairs touch by design.

Simulation (`add_scene_to_builder`, `build_simulation`): a discrete SAP plant,
objects as free bodies, the robot held by its joint PD controllers (desired
state input left to the caller) with gravity switched off for the robot's own
bodies, so the arm holds its pose (exactly what a feed-forward of the robot's
weight would do, without a Python system called at every step; a held object
still weighs on the fingers). Friction choice (SPEC section 1): a moving object's
geometry has zero friction, so it glides like a cart on casters at its initial
velocity until it meets something; static objects keep friction 0.5 against
a ground of friction 0.5, so they stand still until pushed and stop after. The
robot's collisions with the ground are filtered: its base rides on joints.

Both plants hold every object as a body of ONE model instance
(`OBJECTS_INSTANCE`, one body per object, named after it): a diagram's Build
time grows with the cube of the plant's ports and each model instance adds
ports (models.objects_sdf), so one instance per object made a 400-object
scene take 30 s to Build.
"""
from __future__ import annotations

import logging
import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Collection, Sequence

import numpy as np
from pydrake.geometry import (AddContactMaterial, AddRigidHydroelasticProperties, Box, CollisionFilterDeclaration,
                              GeometrySet, HalfSpace, ProximityProperties, SceneGraph)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (AddMultibodyPlant, AddMultibodyPlantSceneGraph, CoulombFriction,
                                     MultibodyPlant, MultibodyPlantConfig)
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import Context, Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_dcg.resources import register_package
from drake_dcg.scene.models import BASE_JOINTS, nominal_positions, objects_sdf, robot_sdf_text
from drake_dcg.scene.schema import Scene

GROUND_FRICTION = 0.5
GROUND_SIZE = (200.0, 200.0, 0.2)  # planning ground box [m]; its top face is z = 0
GROUND_NAME = "ground"
OBJECTS_INSTANCE = "scene_objects"  # the one model instance holding every object's body
# The simulation's SAP time step. 5 ms holds friction grasps of the shipped small objects (10 ms
# let a block slide out of the fingers while the base turned) and runs a pick-and-place about 4x
# faster than 1 ms (benchmarks: `drake-dcg bench simspeed`).
SIMULATION_TIME_STEP = 5e-3
PLANNING_CACHE_SIZE = 3  # planning plants kept for reuse (a 2,000-object plant is tens of MB)


class BuildError(ValueError):
    """A scene or object list that cannot be turned into a plant (names the object)."""


# -- shared pieces ------------------------------------------------------------


class _HalfSpaceDeformableWarning(logging.Filter):
    """Drop Drake's warning that half spaces do not touch deformables.

    A SAP plant logs it at every context creation; these scenes have no
    deformables, and a HalfSpace ground gives far better box contact than a
    big box (a cylinder slid 0.59 m instead of 0.80 m on a box ground).
    """

    def filter(self, record: logging.LogRecord) -> bool:
        return "half spaces are not currently supported for deformable" not in record.getMessage()


if not any(isinstance(f, _HalfSpaceDeformableWarning) for f in logging.getLogger("drake").filters):
    logging.getLogger("drake").addFilter(_HalfSpaceDeformableWarning())


def _parser(plant: MultibodyPlant) -> Parser:
    parser = Parser(plant)
    register_package(parser.package_map())
    return parser


def add_robot(plant: MultibodyPlant, robot: str) -> ModelInstanceIndex:
    """Parse the robot (from its cached SDF string) into `plant`; sets the nominal arm posture."""
    (instance,) = _parser(plant).AddModelsFromString(robot_sdf_text(robot), "sdf")
    for name, q in nominal_positions(robot).items():
        plant.GetJointByName(name, instance).set_default_positions([q])
    return instance


def set_robot_pose(plant: MultibodyPlant, robot_instance: ModelInstanceIndex, pose) -> None:
    """Default positions of base_x, base_y, base_yaw (pose = x, y, yaw)."""
    for name, value in zip(BASE_JOINTS, pose):
        plant.GetJointByName(name, robot_instance).set_default_positions([float(value)])


def object_transform(pose, z: float = 0.0) -> RigidTransform:
    """X_WO of an object at planar pose (x, y, yaw) whose bottom is at height z (0: on the ground)."""
    x, y, yaw = (float(v) for v in pose)
    return RigidTransform(RollPitchYaw(0.0, 0.0, yaw), [x, y, float(z)])


def resting_heights(objects) -> dict[str, float]:
    """Height of every object's bottom: 0 on the floor, else the top of what it rests on (SPEC 9.8
    `rests_on`, stacks followed down; the schema refuses cycles and unknown supports)."""
    by_name = {o.name: o for o in objects}
    out: dict[str, float] = {}

    def bottom(name: str, depth: int = 0) -> float:
        if name in out:
            return out[name]
        support = getattr(by_name[name], "rests_on", None)
        if support in (None, "floor") or support not in by_name or depth > len(by_name):
            z = 0.0
        else:
            z = bottom(support, depth + 1) + float(by_name[support].size[2])
        out[name] = z
        return z

    for o in objects:
        bottom(o.name)
    return out


def _add_objects(plant: MultibodyPlant, parser: Parser, objects, frictionless: bool | None = None) -> dict:
    """Every object as a body of one model instance (module docstring); name -> that instance."""
    if not objects:
        return {}
    try:
        (instance,) = parser.AddModelsFromString(objects_sdf(objects, OBJECTS_INSTANCE, frictionless=frictionless),
                                                 "sdf")
    except RuntimeError as e:
        bad = _first_unbuildable(parser, objects, frictionless)
        raise BuildError(f"object '{bad}': cannot be added to the plant: {e}") from None
    return {o.name: instance for o in objects}


def _first_unbuildable(parser: Parser, objects, frictionless) -> str:
    """The name of the first object whose own model does not parse (for the error message)."""
    for o in objects:
        scratch = Parser(MultibodyPlant(0.0))
        try:
            scratch.AddModelsFromString(objects_sdf([o], OBJECTS_INSTANCE, frictionless=frictionless), "sdf")
        except RuntimeError:
            return o.name
    return objects[0].name


def _check_names(robot: str, objects) -> None:
    seen = {robot, GROUND_NAME}
    for o in objects:
        if o.name in seen:
            raise BuildError(f"object '{o.name}': name already used in the plant")
        seen.add(o.name)


def _geometries(plant: MultibodyPlant, bodies) -> list:
    ids = []
    for body in bodies:
        ids.extend(plant.GetCollisionGeometriesForBody(body))
    return ids


def _robot_bodies(plant: MultibodyPlant, instance: ModelInstanceIndex) -> list:
    return [plant.get_body(i) for i in plant.GetBodyIndices(instance)]


def base_bodies(plant: MultibodyPlant, robot_instance: ModelInstanceIndex) -> list:
    """The bodies rigidly attached to the robot's chassis (`base` frame's body)."""
    base_body = plant.GetFrameByName("base", robot_instance).body()
    return list(plant.GetBodiesWeldedTo(base_body))


# -- planning -----------------------------------------------------------------


@dataclass
class PlanningPlant:
    """A planning diagram: robot base free, objects welded (see module docstring)."""

    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot_instance: ModelInstanceIndex
    object_instances: dict[str, ModelInstanceIndex]
    context: Context  # the diagram's context; plant_context below is the plant's part of it
    robot: str = "mobile_manipulator"
    ground_geometry: object = None

    @property
    def plant_context(self) -> Context:
        return self.plant.GetMyMutableContextFromRoot(self.context)

    def object_body(self, name: str):
        return self.plant.GetBodyByName(name, self.object_instances[name])

    def robot_geometries(self) -> list:
        """Collision geometry ids of every robot body."""
        return _geometries(self.plant, _robot_bodies(self.plant, self.robot_instance))

    def object_geometries(self, name: str) -> list:
        return list(self.plant.GetCollisionGeometriesForBody(self.object_body(name)))


_PLANNING_CACHE: "OrderedDict[tuple, PlanningPlant]" = OrderedDict()
BUILD_STATS = {"planning_builds": 0, "planning_reused": 0, "planning_build_s": 0.0}


def _planning_key(robot: str, objects: Sequence, robot_pose, attached=None, heights=None) -> tuple:
    held = None if not attached else tuple(sorted((n, tuple(np.round(X.GetAsMatrix4().ravel(), 9)))
                                                  for n, X in attached.items()))
    return (robot, None if robot_pose is None else tuple(float(v) for v in robot_pose),
            tuple((o.name, o.type, o.color, tuple(o.size), tuple(o.pose), getattr(o, "rests_on", None))
                  for o in objects), held,
            None if heights is None else tuple(sorted(heights.items())))


def build_planning_plant(robot: str, objects: Sequence, robot_pose=None, *,
                         attached: dict[str, RigidTransform] | None = None,
                         heights: dict[str, float] | None = None) -> PlanningPlant:
    """A planning plant for `robot` among `objects` (WorldObject or ObjectSpec) welded at their poses.

    `robot_pose` (x, y, yaw) sets the base joints' default (and context)
    positions; the arm starts in `models.nominal_positions(robot)`. Object
    geometry always has friction here (friction does not matter to planning).
    The diagram is reused when the same robot, start and object poses were
    built recently (`PLANNING_CACHE_SIZE`); every call gets a fresh context,
    so collision filters a caller sets on its context stay its own.
    """
    key = _planning_key(robot, objects, robot_pose, attached, heights)
    cached = _PLANNING_CACHE.get(key)
    if cached is not None:
        _PLANNING_CACHE.move_to_end(key)
        BUILD_STATS["planning_reused"] += 1
        return replace(cached, context=cached.diagram.CreateDefaultContext())
    t0 = time.perf_counter()
    pp = _build_planning_plant(robot, objects, robot_pose, attached or {}, heights)
    BUILD_STATS["planning_builds"] += 1
    BUILD_STATS["planning_build_s"] += time.perf_counter() - t0
    _PLANNING_CACHE[key] = pp
    while len(_PLANNING_CACHE) > PLANNING_CACHE_SIZE:
        _PLANNING_CACHE.popitem(last=False)
    return replace(pp, context=pp.diagram.CreateDefaultContext())


def clear_planning_cache() -> None:
    """Forget the kept planning plants (benchmarks measuring a cold Build)."""
    _PLANNING_CACHE.clear()


def _build_planning_plant(robot: str, objects: Sequence, robot_pose=None, attached=None,
                          heights=None) -> PlanningPlant:
    _check_names(robot, objects)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    robot_instance = add_robot(plant, robot)
    if robot_pose is not None:
        set_robot_pose(plant, robot_instance, robot_pose)
    parser = _parser(plant)
    object_instances = _add_objects(plant, parser, objects, frictionless=False)
    world = plant.world_frame()
    attached = attached or {}
    z = resting_heights(objects)
    if heights:
        z.update(heights)
    gripper = plant.GetFrameByName("gripper", robot_instance)
    for o in objects:
        body = plant.GetBodyByName(o.name, object_instances[o.name])
        if o.name in attached:  # held: part of the robot (X_GO, the object's frame in the gripper's)
            plant.WeldFrames(gripper, body.body_frame(), attached[o.name])
        else:
            plant.WeldFrames(world, body.body_frame(), object_transform(o.pose, z[o.name]))
    ground = plant.RegisterCollisionGeometry(
        plant.world_body(), RigidTransform([0.0, 0.0, -GROUND_SIZE[2] / 2]), Box(*GROUND_SIZE), GROUND_NAME,
        CoulombFriction(GROUND_FRICTION, GROUND_FRICTION))
    plant.Finalize()
    manager = scene_graph.collision_filter_manager()
    touching = _geometries(plant, base_bodies(plant, robot_instance))
    for name, instance in object_instances.items():
        touching += list(plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name, instance)))
    if touching:
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(GeometrySet(ground), GeometrySet(touching)))
    robot_geometry = _geometries(plant, _robot_bodies(plant, robot_instance))
    for name in attached:  # a held object touches the fingers by design: it is part of the robot
        held = list(plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name, object_instances[name])))
        manager.Apply(CollisionFilterDeclaration().ExcludeBetween(GeometrySet(held), GeometrySet(robot_geometry)))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    return PlanningPlant(diagram, plant, scene_graph, robot_instance, object_instances, context, robot, ground)


# -- simulation -----------------------------------------------------------------


@dataclass
class SimulationParts:
    """What `add_scene_to_builder` added: the plant and the handles a caller needs."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    robot_instance: ModelInstanceIndex
    object_instances: dict[str, ModelInstanceIndex]
    scene: Scene | None = None
    gravity_compensation: bool = True  # the robot's own weight switched off (add_scene_to_builder)
    ground_geometry: object = None
    moving: dict[str, tuple[float, float]] = field(default_factory=dict)
    unreachable: dict[str, tuple] = field(default_factory=dict)  # left out of the plant: name -> scene pose
    weld_constraints: dict = field(default_factory=dict)  # `"grasp": "weld"` only: object -> constraint id

    @property
    def desired_state_input_port(self):
        return self.plant.get_desired_state_input_port(self.robot_instance)

    def object_body(self, name: str):
        return self.plant.GetBodyByName(name, self.object_instances[name])


def _ground_properties() -> ProximityProperties:
    """Friction 0.5 and rigid hydroelastic: small (compliant) objects on the floor touch it over a
    patch; every other object keeps point contact with it (a pair needs one compliant side)."""
    props = ProximityProperties()
    AddContactMaterial(friction=CoulombFriction(GROUND_FRICTION, GROUND_FRICTION), properties=props)
    AddRigidHydroelasticProperties(properties=props)
    return props


def add_scene_to_builder(builder: DiagramBuilder, scene: Scene, *, time_step: float = SIMULATION_TIME_STEP,
                         gravity_compensation: bool = True, unreachable: Collection[str] = (),
                         grasp_welds: dict | None = None, anchored: Collection[str] = ()) -> SimulationParts:
    """Add a SAP plant + SceneGraph holding `scene` to `builder` (plant finalized).

    The robot starts at scene.robot_pose in its nominal posture; objects are
    free bodies at their poses (moving ones frictionless, see the module
    docstring). The robot's desired-state input port is left unconnected:
    connect a trajectory source, or call `hold_robot_still`. Moving objects'
    velocities are set by `set_initial_state` on a context.
    The robot's own weight is switched off (`gravity_compensation`, the
    exact feed-forward Drake's PD controllers lack); `False` keeps it, for
    callers that compute their own feed-forward into the actuation port.
    `unreachable` names static objects that nothing can reach during the
    motion (planning/relevance.anchored_for_simulation: far from the planned
    base path and every moving object's sweep). They are left out of the
    simulated plant: at rest with friction and untouched they would stand
    exactly where the scene puts them, and their distance to the robot is
    beyond the recorded cap, so the recording reads them from the scene
    (`SimulationParts.unreachable`). Even welded, every body costs each time
    step, so a large scene simulates the few objects that can move instead
    of hundreds. `anchored` names static objects welded where they stand
    (sim_anchoring.untouched_objects: nothing comes near them): no contact
    patch on their support costs a time step, and their geometry stays, so
    distances to them are still measured.
    """
    _check_names(scene.robot, scene.objects)
    config = MultibodyPlantConfig(time_step=time_step, discrete_contact_approximation="sap")
    plant, scene_graph = AddMultibodyPlant(config, builder)
    robot_instance = add_robot(plant, scene.robot)
    set_robot_pose(plant, robot_instance, scene.robot_pose)
    parser = _parser(plant)
    left_out = {}
    for o in scene.objects:
        if o.name in unreachable:
            if tuple(o.velocity) != (0.0, 0.0):
                raise BuildError(f"object '{o.name}': a moving object cannot be left out of the simulation")
            left_out[o.name] = tuple(float(v) for v in o.pose)
    object_instances = _add_objects(plant, parser, [o for o in scene.objects if o.name not in left_out])
    moving: dict[str, tuple[float, float]] = {}
    z = resting_heights(scene.objects)
    for o in scene.objects:
        if o.name in left_out:
            continue
        body = plant.GetBodyByName(o.name, object_instances[o.name])
        if o.name in anchored:
            if tuple(o.velocity) != (0.0, 0.0):
                raise BuildError(f"object '{o.name}': a moving object cannot be anchored in the simulation")
            plant.WeldFrames(plant.world_frame(), body.body_frame(), object_transform(o.pose, z[o.name]))
            continue
        plant.SetDefaultFloatingBaseBodyPose(body, object_transform(o.pose, z[o.name]))
        if tuple(o.velocity) != (0.0, 0.0):
            moving[o.name] = (float(o.velocity[0]), float(o.velocity[1]))
    ground = plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), GROUND_NAME,
                                             _ground_properties())
    welds = {}
    if grasp_welds:  # debugging option `"grasp": "weld"`: switched on while held (execution.py)
        gripper = plant.GetFrameByName("gripper", robot_instance)
        for name, (X_OG, _, _) in grasp_welds.items():
            body = plant.GetBodyByName(name, object_instances[name])
            welds[name] = plant.AddWeldConstraint(gripper.body(), gripper.GetFixedPoseInBodyFrame(), body, X_OG)
    plant.RegisterVisualGeometry(plant.world_body(), RigidTransform([0.0, 0.0, -0.005]), Box(40.0, 40.0, 0.01),
                                 "ground_visual", np.array([0.85, 0.85, 0.82, 1.0]))
    if gravity_compensation:  # exact compensation of the robot's own weight (a held object still weighs)
        plant.set_gravity_enabled(robot_instance, False)
    plant.Finalize()
    robot_geometry = _geometries(plant, _robot_bodies(plant, robot_instance))
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(GeometrySet(ground), GeometrySet(robot_geometry)))
    return SimulationParts(plant, scene_graph, robot_instance, object_instances, scene, gravity_compensation,
                           ground, moving,
                           left_out, welds)


def robot_default_state(plant: MultibodyPlant, robot_instance: ModelInstanceIndex) -> np.ndarray:
    """Desired state [q; v] (actuator order) holding the robot at its default positions."""
    qs = []
    for index in plant.GetJointActuatorIndices(robot_instance):
        joint = plant.get_joint_actuator(index).joint()
        qs.append(float(joint.default_positions()[0]))
    return np.concatenate([qs, np.zeros(len(qs))])


def actuated_joint_names(plant: MultibodyPlant, robot_instance: ModelInstanceIndex) -> list[str]:
    """Joint names in the order of the desired-state port ([q; v] each in this order)."""
    return [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(robot_instance)]


def hold_robot_still(builder: DiagramBuilder, parts: SimulationParts) -> ConstantVectorSource:
    """Connect a constant desired state (the robot's initial state) to the robot's PD controllers."""
    source = builder.AddSystem(ConstantVectorSource(robot_default_state(parts.plant, parts.robot_instance)))
    source.set_name("hold_robot_still")
    builder.Connect(source.get_output_port(), parts.desired_state_input_port)
    return source


hold_current_state_source = hold_robot_still  # the name used in the project's issue


def _plant_context(plant: MultibodyPlant, context: Context) -> Context:
    try:
        plant.ValidateContext(context)
        return context
    except (RuntimeError, ValueError):
        return plant.GetMyMutableContextFromRoot(context)


def set_initial_state(parts: SimulationParts, context: Context) -> None:
    """Give moving objects their initial planar velocity (root or plant context)."""
    from pydrake.multibody.math import SpatialVelocity

    plant_context = _plant_context(parts.plant, context)
    for name, (vx, vy) in parts.moving.items():
        V = SpatialVelocity(np.zeros(3), np.array([vx, vy, 0.0]))
        parts.plant.SetFreeBodySpatialVelocity(plant_context, parts.object_body(name), V)


def build_simulation(scene: Scene, *, time_step: float = SIMULATION_TIME_STEP, meshcat=None) -> tuple[Diagram, SimulationParts]:
    """A finished simulation diagram of `scene` with the robot holding still.

    Create the context with `diagram.CreateDefaultContext()` and call
    `set_initial_state(parts, context)` so moving objects move.
    """
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene, time_step=time_step)
    hold_robot_still(builder, parts)
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer

        MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()
    diagram.set_name(f"drake_dcg_{scene.robot}_simulation")
    return diagram, parts
