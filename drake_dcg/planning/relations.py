"""Each SPEC section 4 relation as Drake constraints on the plant's q.

Every function returns Drake `Constraint` evaluators over the *whole* q of the
planning plant, labelled with `set_description(Constraint.describe())`, so the
same object serves `InverseKinematics` (`prog.AddConstraint(c, q)`) and
`KinematicTrajectoryOptimization` (`AddPathPositionConstraint(c, s)`).

Planning thresholds sit inside SPEC's (`Margins`) so the simulated motion still
satisfies SPEC after tracking error. Base relations are written analytically
on the three base joints (`BaseMap`); gripper relations use the plant's
kinematics; contact relations use SceneGraph signed distances.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
from pydrake.multibody.inverse_kinematics import (DistanceConstraint,
                                                  MinimumDistanceLowerBoundConstraint)
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.solvers import LinearConstraint, MathematicalProgram

from drake_dcg import geometry, symbols
from drake_dcg.place_regions import (between_band, footprint_gap, once_waypoint, point_margins,  # noqa: F401
                                     region_margin, side_axes, _left)
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldObject
from drake_dcg.relations.registry import RegisteredNames, get as registered_relation


# The SPEC section 4 relations this module encodes (symbols.register_relation may add others).
ENCODED_RELATIONS = ("proximity", "half_plane_x", "half_plane_y", "orientation", "contact", "side", "between")
ENCODED_RELATIONS = RegisteredNames(ENCODED_RELATIONS)  # and drake_dcg.relations' registered ones


class RelationError(ValueError):
    """A constraint the planner has no Drake encoding for (names the constraint)."""


@dataclass(frozen=True)
class Margins:
    """Planning thresholds, each strictly inside its SPEC section 4 threshold.

    Proximity thresholds follow `Constraint.bound` (SPEC 4 and 8.1: a stated
    distance, or 1.0 m for avoiding along the path), moved inside it by the
    same inset as section 4's defaults (`proximity_radius`).
    """

    near_base_m: float = 0.65            # SPEC: d <= 0.8
    far_base_m: float = 2.15             # SPEC: d >= 2.0 (terminal; the path keeps 1.0, planned at 1.15)
    half_plane_m: float = 0.10           # SPEC: x_X > 0
    orientation_active_deg: float = 7.0  # SPEC: <= 15 deg
    orientation_inverted_deg: float = 173.0  # SPEC: >= 165 deg
    near_gripper_m: float = 0.06         # SPEC: <= 0.10
    far_gripper_m: float = 1.1           # SPEC: >= 1.0
    contact_lower_m: float = 0.001       # SPEC: signed distance <= 0.02
    contact_upper_m: float = 0.006       # close, so tracking error or a nudged free object stays within 0.02
    collision_m: float = 0.045           # SPEC: every body >= 0.02 from X
    influence_m: float = 0.05            # extra distance the collision constraint looks at
    moving_clearance_m: float = 0.05     # base disc (half diagonal) vs a moving object footprint
    side_m: float = 0.10                 # SPEC 9.1: s > h_a and |t| < h_b + (s - h_a)
    between_m: float = 0.08              # SPEC 9.3: inside the band, 0 < (p - a).e < L, |w| <= 0.5
    pass_between_m: float = 0.15         # once: planned within this of the line of centres (through the gap)

    def proximity_radius(self, c: Constraint) -> float:
        """The planning threshold of a proximity constraint: its SPEC bound moved inside by the
        inset of section 4's default (0.15 m for the base, 0.04 / 0.1 m for the gripper); an
        active bound keeps at least 70 % of itself, so small stated distances stay reachable."""
        active = c.expression == "active"
        if c.parent == "base":
            inset = (symbols.PROXIMITY_BASE_ACTIVE_M - self.near_base_m if active
                     else self.far_base_m - symbols.PROXIMITY_BASE_INVERTED_M)
        else:
            inset = (symbols.PROXIMITY_GRIPPER_ACTIVE_M - self.near_gripper_m if active
                     else self.far_gripper_m - symbols.PROXIMITY_GRIPPER_INVERTED_M)
        bound = c.bound
        return bound - min(inset, 0.3 * bound) if active else bound + inset

    def proximity_radii(self, constraints) -> dict:
        """`proximity_radius` of every proximity constraint of a set, where a ring ("about 1.5 m
        from X": within D+0.25 and beyond D-0.25) narrower than the two insets keeps its
        planning radii a quarter of its width inside each SPEC bound instead."""
        cs = [c for c in constraints if c.relation == "proximity"]
        out = {c: self.proximity_radius(c) for c in cs}
        for a in cs:
            for b in cs:
                if (a.expression == "active" and b.expression == "inverted" and (a.parent, a.child) == (b.parent, b.child)
                        and a.stage == b.stage and a.bound > b.bound and out[a] <= out[b]):
                    gap = a.bound - b.bound
                    out[a] = max(out[a], a.bound - gap / 4)
                    out[b] = min(out[b], b.bound + gap / 4)
        return out


# -- helpers -------------------------------------------------------------------

def _evaluator(value_jac, lb, ub, nq: int, description: str):
    """A Drake Constraint over q from a function returning (value, d value/dq) on floats."""

    def f(q):
        if q.dtype == object:
            qv = ExtractValue(q).ravel()
            v, J = value_jac(qv)
            out = InitializeAutoDiff(np.asarray(v, float), np.asarray(J, float) @ ExtractGradient(q))
            return out.ravel()
        return np.asarray(value_jac(np.asarray(q, float))[0], float)

    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(nq, "q")
    binding = prog.AddConstraint(f, np.atleast_1d(lb).astype(float), np.atleast_1d(ub).astype(float), x)
    c = binding.evaluator()
    c.set_description(description)
    return c


def _rect_sqdist(p_X: np.ndarray, half: np.ndarray):
    """Squared distance from a point in the rectangle's frame to it, and its gradient (C1)."""
    e = np.maximum(np.abs(p_X) - half, 0.0)
    return float(e @ e), 2.0 * e * np.sign(p_X)


@dataclass
class BaseMap:
    """base origin (x, y) and yaw in the world as an affine function of q.

    The bases of SPEC section 2 are prismatic x, prismatic y, revolute yaw, so
    p_W = p0 + A q[ix, iy] and yaw_W = yaw0 + q[iyaw]; checked numerically at
    construction.
    """

    nq: int
    ix: int
    iy: int
    iyaw: int
    A: np.ndarray
    p0: np.ndarray
    yaw0: float

    @staticmethod
    def from_plant(plant, plant_context, robot_instance) -> "BaseMap":
        ix = plant.GetJointByName("base_x", robot_instance).position_start()
        iy = plant.GetJointByName("base_y", robot_instance).position_start()
        iyaw = plant.GetJointByName("base_yaw", robot_instance).position_start()
        frame = plant.GetFrameByName("base", robot_instance)
        q_saved = plant.GetPositions(plant_context).copy()
        nq = plant.num_positions()

        def pose(q):
            plant.SetPositions(plant_context, q)
            X = frame.CalcPoseInWorld(plant_context)
            R = X.rotation().matrix()
            return X.translation()[:2].copy(), math.atan2(R[1, 0], R[0, 0])

        q0 = np.zeros(nq)
        p0, yaw0 = pose(q0)
        q = q0.copy(); q[ix] = 1.0
        ax = pose(q)[0] - p0
        q = q0.copy(); q[iy] = 1.0
        ay = pose(q)[0] - p0
        A = np.column_stack([ax, ay])
        q = q0.copy(); q[ix], q[iy], q[iyaw] = 0.7, -1.3, 0.9
        p, yaw = pose(q)
        plant.SetPositions(plant_context, q_saved)
        bm = BaseMap(nq, ix, iy, iyaw, A, p0, yaw0)
        if np.linalg.norm(p - bm.xy(q)) > 1e-6 or abs(math.remainder(yaw - bm.yaw(q), 2 * math.pi)) > 1e-6:
            raise RelationError("the robot's base is not prismatic x, prismatic y, revolute yaw from the world")
        return bm

    def xy(self, q) -> np.ndarray:
        return self.p0 + self.A @ np.array([q[self.ix], q[self.iy]])

    def yaw(self, q) -> float:
        return self.yaw0 + q[self.iyaw]

    def pose(self, q) -> tuple[float, float, float]:
        p = self.xy(q)
        return float(p[0]), float(p[1]), float(self.yaw(q))

    def q_for(self, x: float, y: float, yaw: float, q_template) -> np.ndarray:
        """q with the base at world pose (x, y, yaw), other joints from q_template."""
        q = np.array(q_template, float).copy()
        qxy = np.linalg.solve(self.A, np.array([x, y]) - self.p0)
        q[self.ix], q[self.iy] = qxy
        q[self.iyaw] = yaw - self.yaw0
        return q

    def _jac_xy(self) -> np.ndarray:
        J = np.zeros((2, self.nq))
        J[:, self.ix] = self.A[:, 0]
        J[:, self.iy] = self.A[:, 1]
        return J


# -- base relations ------------------------------------------------------------

def base_proximity(bm: BaseMap, obj: WorldObject, active: bool, m: Margins, description: str,
                   radius: float | None = None):
    """d(base origin, footprint) <= radius (active) or >= radius (inverted), as squared distances
    (radius: `Margins.proximity_radius` of the constraint; section 4's defaults when None)."""
    c, yaw = np.array(obj.pose[:2]), obj.pose[2]
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    half = np.array(obj.size[:2]) / 2.0
    Jxy = bm._jac_xy()

    def vj(q):
        p_X = R.T @ (bm.xy(q) - c)
        v, g = _rect_sqdist(p_X, half)
        return np.array([v]), (g @ R.T @ Jxy)[None, :]

    r = radius if radius is not None else (m.near_base_m if active else m.far_base_m)
    if active:
        return _evaluator(vj, 0.0, r * r, bm.nq, description)
    return _evaluator(vj, r * r, np.inf, bm.nq, description)


def base_half_plane(bm: BaseMap, obj: WorldObject, axis: int, positive: bool, m: Margins, description: str):
    """x_X (axis 0) or y_X (axis 1) of the base origin beyond +-margin: linear in q."""
    c, yaw = np.array(obj.pose[:2]), obj.pose[2]
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    row = R.T[axis]  # p_X[axis] = row @ (p0 + A qxy - c)
    a = (row @ bm._jac_xy())[None, :]
    b = float(row @ (bm.p0 - c))
    if positive:
        lc = LinearConstraint(a, np.array([m.half_plane_m - b]), np.array([np.inf]))
    else:
        lc = LinearConstraint(a, np.array([-np.inf]), np.array([-m.half_plane_m - b]))
    lc.set_description(description)
    return lc


def base_orientation(bm: BaseMap, target_xy, active: bool, m: Margins, description: str):
    """cos(angle between base +x and the direction to the target) >= cos(7 deg) (or <= cos(173 deg))."""
    c = np.array(target_xy, float)
    Jxy = bm._jac_xy()

    def vj(q):
        yaw = bm.yaw(q)
        u = np.array([math.cos(yaw), math.sin(yaw)])
        up = np.array([-math.sin(yaw), math.cos(yaw)])
        d = c - bm.xy(q)
        n = max(float(np.linalg.norm(d)), 1e-6)
        e = d / n
        f = float(u @ e)
        dfdp = -(u - f * e) / n
        J = dfdp @ Jxy
        J[bm.iyaw] += float(up @ e)
        return np.array([f]), J[None, :]

    if active:
        return _evaluator(vj, math.cos(math.radians(m.orientation_active_deg)), 1.0, bm.nq, description)
    return _evaluator(vj, -1.0, math.cos(math.radians(m.orientation_inverted_deg)), bm.nq, description)


def base_workspace(bm: BaseMap, workspace, inset: float = 0.35):
    """The base origin stays inside the scene's workspace rectangle (inset by half a footprint)."""
    x0, x1, y0, y1 = workspace
    lc = LinearConstraint(bm._jac_xy(),
                          np.array([x0 + inset, y0 + inset]) - bm.p0, np.array([x1 - inset, y1 - inset]) - bm.p0)
    lc.set_description("base inside the scene workspace")
    return lc


def base_clear_of_moving(bm: BaseMap, pose, size, clearance: float, description: str):
    """The base disc (radius `clearance`) clear of a footprint at `pose` (a moving object at some time)."""
    fake = WorldObject("moving", "box", None, tuple(size), tuple(pose))
    return base_proximity(bm, fake, False, Margins(), description, radius=clearance)


# -- gripper relations ----------------------------------------------------------

class GripperPoint:
    """World position of the gripper origin and its Jacobian in q (all joints 1-dof, v = qdot)."""

    def __init__(self, plant, plant_context, robot_instance):
        self.plant, self.context = plant, plant_context
        self.frame = plant.GetFrameByName("gripper", robot_instance)
        self.nq = plant.num_positions()
        if plant.num_velocities() != self.nq:
            raise RelationError("the planning plant must have v = qdot (no floating bodies)")

    def eval(self, q):
        plant, ctx, W = self.plant, self.context, self.plant.world_frame()
        if not np.array_equal(plant.GetPositions(ctx), q):
            plant.SetPositions(ctx, q)
        p = plant.CalcPointsPositions(ctx, self.frame, np.zeros(3), W).ravel()
        J = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kQDot, self.frame, np.zeros(3), W, W)
        return p, J


def _box_sqdist(p_W, obj: WorldObject):
    """Squared 3-D distance from a world point to the object's box (z in [0, h]) and d/dp_W."""
    c, yaw = np.array(obj.pose[:2]), obj.pose[2]
    cs, sn = math.cos(yaw), math.sin(yaw)
    R = np.array([[cs, -sn, 0], [sn, cs, 0], [0, 0, 1]])
    h = obj.size[2]
    p_X = R.T @ (p_W - np.array([c[0], c[1], h / 2]))
    half = np.array([obj.size[0] / 2, obj.size[1] / 2, h / 2])
    v, g = _rect_sqdist(p_X, half)
    return v, g @ R.T


def gripper_proximity(gp: GripperPoint, obj: WorldObject, active: bool, m: Margins, description: str,
                      radius: float | None = None):
    """3-D distance from the gripper origin to the object's box within / beyond radius."""
    r = radius if radius is not None else (m.near_gripper_m if active else m.far_gripper_m)

    def vj(q):
        p, J = gp.eval(q)
        v, g = _box_sqdist(p, obj)
        return np.array([v]), (g @ J)[None, :]

    if active:
        return _evaluator(vj, 0.0, r * r, gp.nq, description)
    return _evaluator(vj, r * r, np.inf, gp.nq, description)


# -- geometry (contact) relations -------------------------------------------------

@dataclass
class GeometryIndex:
    """Collision geometries of the robot, its gripper (bodies at or below the gripper's body) and objects."""

    robot: list
    gripper: list
    objects: dict  # name -> [GeometryId]

    @staticmethod
    def from_plant(plant, robot_instance, object_instances: dict) -> "GeometryIndex":
        def geoms(bodies):
            return [g for b in bodies for g in plant.GetCollisionGeometriesForBody(b)]

        robot_bodies = [plant.get_body(i) for i in plant.GetBodyIndices(robot_instance)]
        gbody = plant.GetFrameByName("gripper", robot_instance).body()
        gripper_bodies = [b for b in robot_bodies if _is_descendant(plant, b, gbody)]
        return GeometryIndex(geoms(robot_bodies), geoms(gripper_bodies),
                             {n: geoms([plant.GetBodyByName(n, mi)])  # one body per object, named after it
                              for n, mi in object_instances.items()})


def _is_descendant(plant, body, ancestor) -> bool:
    b = body
    world = plant.world_body()
    while True:
        if b.index() == ancestor.index():
            return True
        if b.index() == world.index():
            return False
        joint = _joint_to_parent(plant, b)
        if joint is None:
            return False
        b = joint.parent_body()


def _joint_to_parent(plant, body):
    for ji in plant.GetJointIndices(body.model_instance()):
        j = plant.get_joint(ji)
        if j.child_body().index() == body.index():
            return j
    return None


def filter_robot_pairs(scene_graph, sg_context, gi: GeometryIndex, *, keep_objects=()) -> None:
    """Leave only robot-vs-object pairs in the context's collision filter (self and object pairs off).

    `keep_objects` restricts the robot-object pairs kept to those objects (others filtered too).
    """
    cfm = scene_graph.collision_filter_manager(sg_context)
    decl = CollisionFilterDeclaration().ExcludeWithin(GeometrySet(gi.robot))
    all_obj = [g for gs in gi.objects.values() for g in gs]
    if all_obj:
        decl.ExcludeWithin(GeometrySet(all_obj))
    cfm.Apply(decl)
    for name, gs in gi.objects.items():
        if name not in keep_objects and gs:
            cfm.Apply(CollisionFilterDeclaration().ExcludeBetween(GeometrySet(gi.robot), GeometrySet(gs)))


def exclude_pairs(scene_graph, sg_context, geoms_a, geoms_b) -> None:
    if geoms_a and geoms_b:
        scene_graph.collision_filter_manager(sg_context).Apply(
            CollisionFilterDeclaration().ExcludeBetween(GeometrySet(list(geoms_a)), GeometrySet(list(geoms_b))))


def collision_avoidance(plant, plant_context, m: Margins, description: str):
    """Every unfiltered (robot, object) geometry pair at least collision_m apart."""
    c = MinimumDistanceLowerBoundConstraint(plant=plant, bound=m.collision_m, plant_context=plant_context,
                                            influence_distance_offset=m.influence_m)
    c.set_description(description)
    return c


def gripper_contact(plant, plant_context, pair, m: Margins, description: str):
    """Signed distance of one (gripper geometry, object geometry) pair within [lower, upper]."""
    c = DistanceConstraint(plant=plant, geometry_pair=pair, plant_context=plant_context,
                           distance_lower=m.contact_lower_m, distance_upper=m.contact_upper_m)
    c.set_description(description)
    return c


def no_penetration(plant, plant_context, pair, description: str, lower: float = 0.0):
    c = DistanceConstraint(plant=plant, geometry_pair=pair, plant_context=plant_context,
                           distance_lower=lower, distance_upper=np.inf)
    c.set_description(description)
    return c


def label(c: Constraint) -> str:
    """The description given to every Drake constraint that encodes c."""
    return f"{c.describe()} [{c.relation}({c.parent}, {c.child}, {c.window}, {c.expression})]"


# -- SPEC section 4 measures (numpy; shared by the planner's dense check and the judge) --------

def spec_margin(c: Constraint, *, base, gripper, obj: WorldObject, robot_distance: float | None = None,
                gripper_distance: float | None = None, obj2: WorldObject | None = None,
                start_xy=None) -> float:
    """How far one sample is inside SPEC's threshold for c (>= 0 holds; half-planes need > 0).

    base: (x, y, yaw); gripper: (x, y, z); obj: the object at the sample's
    time; robot_distance / gripper_distance: minimum signed distance from any
    robot / gripper geometry to the object's geometry (None: not measured).
    """
    a = c.expression == "active"
    spec = registered_relation(c.relation)
    if spec is not None:  # drake_dcg.relations: the relation's own geometry at the base point
        return float(spec.margins_at(c, np.asarray(base[:2], float)[None, :], obj, obj2, start_xy)[0])
    if c.relation in ("side", "between"):  # SPEC 9.1 / 9.3 (obj2: between's second object)
        return float(region_margin(c, np.asarray(base[:2], float), obj, obj2, start_xy))
    if c.relation == "proximity" and c.parent == "base":
        d = obj.footprint_distance(base[:2])
        return c.bound - d if a else d - c.bound
    if c.relation == "proximity":
        d = float(geometry.box_distance_3d(np.asarray(gripper, float), obj.pose, obj.size))
        return c.bound - d if a else d - c.bound
    if c.relation in ("half_plane_x", "half_plane_y"):
        x, y = obj.in_frame(base[:2])
        v = float(x if c.relation == "half_plane_x" else y)
        return v if a else -v
    if c.relation == "orientation":
        ang = math.degrees(geometry.angle_to(base, obj.center))
        return symbols.ORIENTATION_ACTIVE_DEG - ang if a else ang - symbols.ORIENTATION_INVERTED_DEG
    if c.relation != "contact":
        raise RelationError(f"no SPEC measure for relation '{c.relation}' ({c.to_dict()})")
    d = gripper_distance if c.parent == "gripper" else robot_distance
    if d is None:
        return float("nan")
    return symbols.CONTACT_M - d if a else d - symbols.CONTACT_M


def holds(c: Constraint, margin: float) -> bool:
    """SPEC's inequality on a margin: strict for half-planes (x_X > 0), closed otherwise."""
    if math.isnan(margin):
        return False
    return margin > 0 if c.relation in STRICT_RELATIONS else margin >= -1e-9


# Relations whose SPEC inequality is strict (x_X > 0; beyond a face; strictly between).
STRICT_RELATIONS = ("half_plane_x", "half_plane_y", "side", "between")
STRICT_RELATIONS = RegisteredNames(STRICT_RELATIONS, "strict")  # and registered ones with strict=True


# -- moving objects, exact in time (variables: base control points and the duration) -----------

class MovingFootprint:
    """A footprint gliding at constant velocity from `pose` until `stop_s` (then at rest)."""

    def __init__(self, obj: WorldObject, stop_s: float):
        self.obj = obj
        self.c0 = np.array(obj.pose[:2], float)
        self.v = np.array(obj.velocity, float)
        self.stop_s = float(stop_s)
        yaw = obj.pose[2]
        self.R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        self.half = np.array(obj.size[:2]) / 2.0

    def centre(self, t: float):
        """Centre at time t and its derivative in t."""
        if t < self.stop_s:
            return self.c0 + self.v * t, self.v
        return self.c0 + self.v * self.stop_s, np.zeros(2)


def moving_base_relation(kind: str, bm: BaseMap, mf: MovingFootprint, basis_values: np.ndarray, s: float,
                         offset_s: float, lb: float, ub: float, description: str):
    """A base relation to a moving footprint at path time s, judged at t = s * duration + offset_s.

    kind: "sqdist" (squared distance from the base origin to the footprint) or
    "x" / "y" (the base origin in the object's frame). Variables, in order: the
    base-x control points, the base-y control points, the duration.
    """
    B = np.asarray(basis_values, float)
    n = len(B)

    def vj(x):
        cx, cy, T = x[:n], x[n:2 * n], x[2 * n]
        qxy = np.array([B @ cx, B @ cy])
        p = bm.p0 + bm.A @ qxy
        c, dc = mf.centre(s * T + offset_s)
        p_X = mf.R.T @ (p - c)
        if kind == "sqdist":
            v, g = _rect_sqdist(p_X, mf.half)
            row = g @ mf.R.T            # d v / d p
        else:
            i = 0 if kind == "x" else 1
            v = float(p_X[i])
            row = mf.R.T[i]
        dq = row @ bm.A                 # d v / d (qx, qy)
        J = np.concatenate([dq[0] * B, dq[1] * B, [-(row @ dc) * s]])
        return np.array([v]), J[None, :]

    return _evaluator(vj, lb, ub, 2 * n + 1, description)


# -- SPEC 9.1 side and 9.3 between: linear in the base position once the axes are fixed ------

def _linear_on_q(bm: BaseMap, rows, lower, upper, description: str):
    """rows @ p_W(q) in [lower, upper], p_W the base origin: a LinearConstraint on the whole q."""
    rows = np.atleast_2d(np.asarray(rows, float))
    A = rows @ bm._jac_xy()
    off = rows @ bm.p0
    lc = LinearConstraint(A, np.asarray(lower, float) - off, np.asarray(upper, float) - off)
    lc.set_description(description)
    return lc


def base_side(bm: BaseMap, obj: WorldObject, side: str, frame: str, start_xy, active: bool, m: Margins,
              description: str):
    """SPEC 9.1's wedge for the base origin. Active: three linear inequalities (beyond the face,
    inside both 45-degree edges), margin `side_m` inside. Inverted: outside the wedge, a
    max of the three, as one nonlinear constraint (terminal only, SPEC 9.1)."""
    ax = side_axes(obj, side, frame, start_xy)
    if active:
        ca, cb = float(ax.a @ ax.c), float(ax.b @ ax.c)
        rows = [ax.a, ax.a - ax.b, ax.a + ax.b]
        k = ax.h_a - ax.h_b
        lower = [ax.h_a + ca + m.side_m, k + ca - cb + m.side_m, k + ca + cb + m.side_m]
        return [_linear_on_q(bm, rows, lower, [np.inf] * 3, description)]
    Jxy = bm._jac_xy()

    def vj(q):
        p = bm.xy(q)
        s, t = ax.st(p)
        cands = [(ax.h_a - s, -ax.a), (t - (s - ax.h_a) - ax.h_b, ax.b - ax.a), (-t - (s - ax.h_a) - ax.h_b, -ax.b - ax.a)]
        v, g = max(cands, key=lambda x: x[0])
        return np.array([v]), (g @ Jxy)[None, :]

    return [_evaluator(vj, m.side_m, np.inf, bm.nq, description)]


def base_between(bm: BaseMap, obj: WorldObject, obj2: WorldObject, active: bool, m: Margins, description: str,
                 passing: bool = False):
    """SPEC 9.3's band for the base origin. Active: four linear inequalities (along the line of
    centres inside (0, L), within the half-width of it), margin `between_m` inside; the
    footprints are kept clear by collision avoidance. Inverted: outside the band (terminal)."""
    band = between_band(obj, obj2)
    e, n = band.e, _left(band.e)
    ea, na = float(e @ band.a), float(n @ band.a)
    if active:
        h = band.half_width - m.between_m
        if passing:  # SPEC 9.3 holds anywhere in the band; passing through means crossing the gap itself
            h = min(h, m.pass_between_m)
        return [_linear_on_q(bm, [e, n], [ea + m.between_m, na - h], [ea + band.L - m.between_m, na + h],
                             description)]
    Jxy = bm._jac_xy()

    def vj(q):
        d = bm.xy(q) - band.a
        s, w = float(d @ e), float(d @ n)
        cands = [(-s, -e), (s - band.L, e), (abs(w) - band.half_width, np.sign(w) * n)]
        v, g = max(cands, key=lambda x: x[0])
        return np.array([v]), (g @ Jxy)[None, :]

    return [_evaluator(vj, m.between_m, np.inf, bm.nq, description)]


def encode_region(bm: BaseMap, c: Constraint, world, m: Margins, description: str) -> list:
    """side / between of the base as Drake constraints on q (objects and the start from `world`)."""
    a = c.expression == "active"
    o = world.object(c.child)
    if c.relation == "side":
        return base_side(bm, o, c.side, c.frame, world.start_xy, a, m, description)
    return base_between(bm, o, world.object(c.child2), a, m, description, passing=c.window == "once")
