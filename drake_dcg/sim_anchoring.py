"""Which objects a pick-and-place simulation may weld where they stand, and why that is honest.

Every free body resting on a support costs each SAP time step its contact patch, even standing
still. An object that nothing comes near during the planned motion stands still anyway: at rest
with friction, untouched, it stays where the scene puts it. So `untouched_objects` lists the
objects that stay more than `ANCHOR_MARGIN_M` (signed distance, exact from the planning plant)
from every robot geometry at every sample of the plan, and whose footprint stays that far (plus
the held object's half diagonal) from the centre of every object while it is carried; the
simulation welds those in place (scene/build.add_scene_to_builder `anchored`). Welded bodies keep
their geometry, so the robot's recorded distances to them stay exact and any contact is still
judged. Never welded: moving objects, the objects the set names (held, placed, the parents of
on / proximity / side / between), where a held object rested and where it is put, and anything
resting on an object that stays free (it could be carried along).
"""
from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np

ANCHOR_MARGIN_M = 0.15  # far beyond the base's tracking error (peak under 4 cm) and a slipping grasp's sway


def untouched_objects(scene, result, constraints: Sequence = (), *,
                      margin: float = ANCHOR_MARGIN_M) -> set[str]:
    """Names of the static objects a ManipulationResult's motion never comes within `margin` of."""
    from drake_dcg.geometry import rect_distance
    from drake_dcg.scene.build import build_planning_plant
    from drake_dcg.planning import relations as rel

    if result is None or getattr(result, "q", None) is None or not scene.objects:
        return set()
    free = set(_named(constraints))
    free |= {o.name for o in scene.objects if tuple(getattr(o, "velocity", (0.0, 0.0))) != (0.0, 0.0)}
    held = dict(getattr(result, "held_intervals", {}) or {})
    supports = {o.name: getattr(o, "rests_on", None) for o in scene.objects}
    for name in held:
        free.add(name)
        if supports.get(name):
            free.add(supports[name])
    for place in (getattr(result, "placements", {}) or {}).values():
        free.add(place[4])
    candidates = [o for o in scene.objects if o.name not in free]
    if not candidates:
        return set()
    pp = build_planning_plant(scene.robot, scene.objects)
    plant, ctx = pp.plant, pp.plant_context
    gi = rel.GeometryIndex.from_plant(plant, pp.robot_instance, pp.object_instances)
    robot = set(gi.robot)
    owner = {g: n for n, gs in gi.objects.items() for g in gs}
    near: set[str] = set()
    G = plant.GetFrameByName("gripper", pp.robot_instance)
    sizes = {o.name: o.size for o in scene.objects}
    for t, q in zip(result.t, result.q):
        plant.SetPositions(ctx, q)
        query = plant.get_geometry_query_input_port().Eval(ctx)
        for p in query.ComputeSignedDistancePairwiseClosestPoints(margin):
            for a, b in ((p.id_A, p.id_B), (p.id_B, p.id_A)):
                if a in robot and b in owner:
                    near.add(owner[b])
        for name, (X_OG, t_on, t_off) in held.items():
            if not (t_on - 0.5 <= t <= t_off + 0.5):  # from just before the close to just after the open
                continue
            c = (G.CalcPoseInWorld(ctx) @ X_OG.inverse()).translation()
            reach = 0.5 * math.hypot(*sizes[name][:2]) + margin
            for o in candidates:
                if o.name not in near and float(rect_distance(c[:2], o.pose, o.size[:2])) < reach:
                    near.add(o.name)
    free |= near
    changed = True
    while changed:  # what rests on a free object may be carried along with it
        changed = False
        for o in scene.objects:
            if o.name not in free and supports.get(o.name) in free:
                free.add(o.name)
                changed = True
    return {o.name for o in scene.objects if o.name not in free}


def _named(constraints: Iterable) -> set[str]:
    """The objects the set's own relations name (moved objects and the objects they go on / beside);
    the implicit contact(robot, Y) constraints name every object and do not count."""
    from drake_dcg.symbols import scene_objects_of

    out = set()
    for c in constraints:
        if not c.is_implicit_collision:
            out.update(scene_objects_of(c))
    return out
