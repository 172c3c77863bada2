"""WorldModel: the symbolic snapshot of a scene that the grounding model reads.

Semantics (type, colour, size) come from the scene; poses come from the scene
or, through `WorldModel.from_plant_context`, from a Drake plant. All queries
are cheap numpy; nothing here builds Drake systems.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from drake_dcg import geometry
from drake_dcg.scene.schema import ObjectSpec, Scene


@dataclass(frozen=True)
class WorldObject(ObjectSpec):
    """A scene object at one instant: the scene's fields plus the geometric queries."""

    @property
    def footprint_area(self) -> float:
        return self.size[0] * self.size[1]

    @property
    def height(self) -> float:
        return self.size[2]

    @property
    def center(self) -> np.ndarray:
        return np.array(self.pose[:2])

    def footprint_distance(self, p_W) -> float:
        """SPEC d(p, X): horizontal distance from p to the footprint, 0 inside."""
        return float(geometry.rect_distance(p_W, self.pose, self.size))

    def in_frame(self, p_W) -> np.ndarray:
        """p_X: a world point in this object's frame (x front, y left)."""
        return geometry.to_local(p_W, self.pose)


@dataclass(frozen=True)
class WorldModel:
    """Objects, robot and robot bodies at one instant."""

    objects: tuple[WorldObject, ...]
    robot: str = "mobile_manipulator"
    robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gripper_position: tuple[float, float, float] | None = None
    body_poses: dict[str, tuple[float, ...]] = field(default_factory=dict, compare=False)
    workspace: tuple[float, float, float, float] = (-6.0, 6.0, -6.0, 6.0)

    @staticmethod
    def from_scene(scene: Scene) -> "WorldModel":
        return WorldModel(
            objects=tuple(WorldObject(o.name, o.type, o.color, o.size, o.pose, o.velocity, o.rests_on, o.mass, o.z)
                          for o in scene.objects),
            robot=scene.robot, robot_pose=scene.robot_pose, workspace=scene.workspace)

    @staticmethod
    def from_plant_context(plant, context, scene: Scene) -> "WorldModel":
        """Poses read from a MultibodyPlant context (objects are model instances named as in the scene)."""
        from pydrake.math import RollPitchYaw  # Drake only in this function

        from drake_dcg.scene.build import OBJECTS_INSTANCE

        objects = []
        instance = plant.GetModelInstanceByName(OBJECTS_INSTANCE) if scene.objects else None
        for o in scene.objects:
            body = plant.GetBodyByName(o.name, instance)
            X_WB = plant.EvalBodyPoseInWorld(context, body)
            V_WB = plant.EvalBodySpatialVelocityInWorld(context, body)
            yaw = RollPitchYaw(X_WB.rotation()).yaw_angle()
            p = X_WB.translation()
            v = V_WB.translational()
            objects.append(WorldObject(o.name, o.type, o.color, o.size,
                                       (float(p[0]), float(p[1]), float(yaw)), (float(v[0]), float(v[1])),
                                       o.rests_on, o.mass, float(p[2])))
        robot_instance = plant.GetModelInstanceByName(scene.robot)
        X_WBase = plant.CalcRelativeTransform(context, plant.world_frame(),
                                              plant.GetFrameByName("base", robot_instance))
        X_WG = plant.CalcRelativeTransform(context, plant.world_frame(),
                                           plant.GetFrameByName("gripper", robot_instance))
        base_yaw = RollPitchYaw(X_WBase.rotation()).yaw_angle()
        bp = X_WBase.translation()
        bodies = {}
        for index in plant.GetBodyIndices(robot_instance):
            body = plant.get_body(index)
            p = plant.EvalBodyPoseInWorld(context, body).translation()
            bodies[body.name()] = tuple(float(x) for x in p)
        return WorldModel(tuple(objects), scene.robot, (float(bp[0]), float(bp[1]), float(base_yaw)),
                          tuple(float(x) for x in X_WG.translation()), bodies, scene.workspace)

    # -- lookups -----------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)

    @functools.cached_property
    def _by_name(self) -> dict[str, WorldObject]:
        # Built once per snapshot: the dense check looks objects up hundreds of times per sample.
        return {o.name: o for o in self.objects}

    def object(self, name: str) -> WorldObject:
        try:
            return self._by_name[name]
        except KeyError:
            raise KeyError(f"no object named '{name}' in the world (objects: {', '.join(self.names)})") from None

    def of_type(self, otype: str | None) -> tuple[WorldObject, ...]:
        if otype in (None, "*"):
            return self.objects
        return tuple(o for o in self.objects if o.type == otype)

    # -- spatial queries ----------------------------------------------------
    def distance_from_robot(self, name: str) -> float:
        """Distance from the robot base origin to the object's footprint (SPEC 'nearest')."""
        return self.object(name).footprint_distance(self.robot_pose[:2])

    def relation_between(self, relation: str, subject: str, landmark: str) -> bool:
        """Whether `subject`'s centre satisfies a SPEC region of `landmark`
        (near, far, front, back, left, right; half-planes in the landmark frame).

        Region semantics match the base relations of SPEC section 4:
        near = d <= 0.8, far = d >= 2.0, front/back/left/right = near plus the half-plane.
        """
        s, l = self.object(subject), self.object(landmark)
        d = l.footprint_distance(s.center)
        x, y = l.in_frame(s.center)
        near = d <= NEAR_M
        return {"near": near, "far": d >= FAR_M,
                "front": near and x > 0, "back": near and x < 0,
                "left": near and y > 0, "right": near and y < 0}[relation]

    def extreme(self, names, prop: str, direction: str) -> tuple[str, ...]:
        """The names among `names` with the max/min of prop ('area', 'height', 'distance').

        Returns every name tied at the extreme (ties within 1e-6), so callers can
        refuse ambiguous superlatives.
        """
        names = list(names)
        if not names:
            return ()
        values = np.array([self._property(n, prop) for n in names])
        target = values.max() if direction == "max" else values.min()
        return tuple(n for n, v in zip(names, values) if abs(v - target) <= 1e-6)

    def _property(self, name: str, prop: str) -> float:
        o = self.object(name)
        if prop == "area":
            return o.footprint_area
        if prop == "height":
            return o.height
        if prop == "distance":
            return self.distance_from_robot(name)
        raise ValueError(f"unknown property '{prop}'")

    def moved_to(self, t: float) -> "WorldModel":
        """The world with every object advanced at its velocity by t seconds (no contacts)."""
        objs = tuple(replace(o, pose=(o.pose[0] + o.velocity[0] * t, o.pose[1] + o.velocity[1] * t, o.pose[2]))
                     for o in self.objects)
        return replace(self, objects=objs)

    def to_dict(self) -> dict[str, Any]:
        return {"objects": [o.to_dict() for o in self.objects]}


NEAR_M = 0.8
FAR_M = 2.0
