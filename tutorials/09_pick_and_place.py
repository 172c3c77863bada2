"""Tutorial 9: pick up a block and put it on a shelf, composed in a Drake diagram.

What you will learn:
  - a SPEC 9.8 constraint set for pick and place: `holding(gripper, X)` ends
    stage 1, `on(X, Y)` ends stage 2 (the implicit collision constraints leave
    out the object the set moves),
  - that the same `ConstraintPlanner` of tutorial 3 plans it: grasps, the
    phases of a pick (approach, pre-grasp, straight-line approach, close, lift)
    and of a place (carry, pre-place, descend, open, retreat), with the fingers
    commanded as joints of the trajectory; its `status` port names the phase
    (reaching, grasping, carrying, placing),
  - that the block is held by friction: it is a free body, the finger pads and
    its compliant skin touch in Drake's SAP solver, nothing welds it,
  - how to read the block's simulated pose and the fingers' opening from the
    plant's context, and judge the result as `run` does.

Run it:
    python tutorials/09_pick_and_place.py
    python tutorials/09_pick_and_place.py --test   # what the test suite runs (a shorter carry)

It writes, under --out (default ./tutorial_out/09): result.png (the block's path
seen from above and from the side).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from drake_dcg.scene.build import add_scene_to_builder
from drake_dcg.scene.schema import parse_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.systems import ConstraintPlanner, advance_until_done, constant_constraints, make_simulator


def scene(short: bool):
    shelf = [0.0, 1.3, 1.5708] if short else [-0.6, 1.8, 1.5708]
    return parse_scene({
        "robot": "mobile_manipulator", "robot_pose": [0.0, 0.0, 0.0], "workspace": [-3, 3, -3, 3],
        "objects": [
            {"name": "oak_table", "type": "table", "size": [0.6, 0.8, 0.5], "pose": [1.05, 0.0, 0.0]},
            {"name": "blue_block", "type": "block", "color": "blue", "pose": [0.9, 0.1, 0.0], "rests_on": "oak_table"},
            {"name": "black_shelf", "type": "shelf", "color": "black", "size": [0.4, 0.8, 0.6], "pose": shelf},
        ]}, "tutorial 09")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Pick and place in a Drake diagram.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite")
    ap.add_argument("--out", default="tutorial_out/09", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    s = scene(args.test)
    constraints = with_implicit_constraints([Constraint("holding", "gripper", "blue_block", stage=1),
                                             Constraint("on", "blue_block", "black_shelf", stage=2)], s.names)
    print("The set:")
    for c in constraints:
        print("  " + c.describe())

    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, s)          # SAP plant; the block is a free body
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=s)
    builder.Connect(constant_constraints(builder, constraints).get_output_port(), planner.constraints_input)
    diagram = builder.Build()
    simulator = make_simulator(diagram, parts)
    root = simulator.get_mutable_context()
    pctx = planner.GetMyContextFromRoot(root)
    plant_ctx = parts.plant.GetMyContextFromRoot(root)
    block = parts.object_body("blue_block")
    fingers = [parts.plant.GetJointByName(f"finger_{k}_joint", parts.robot_instance) for k in ("left", "right")]
    path, phases = [], []

    def on_step(context):
        path.append(parts.plant.EvalBodyPoseInWorld(plant_ctx, block).translation().copy())
        phase = planner.status(pctx).phase
        if phase and (not phases or phases[-1][0] != phase):
            opening = sum(j.get_translation(plant_ctx) for j in fingers)
            phases.append((phase, context.get_time(), opening))

    status = advance_until_done(simulator, planner, cap_s=60.0, on_step=on_step)
    print(f"planner status: {status.state} ({status.message})")
    for phase, t, opening in phases:
        print(f"  {t:6.2f} s  {phase:9s} fingers open {opening:.3f} m")
    end = path[-1]
    top = 0.6
    print(f"blue_block ends at ({end[0]:.2f}, {end[1]:.2f}), its bottom {end[2]:.3f} m high "
          f"(the shelf's top: {top:.2f} m)")
    print(f"on the shelf: {abs(end[2] - top) <= 0.01}")

    from drake_dcg.experiments.common import pyplot

    plt = pyplot()
    P = np.array(path)
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(P[:, 0], P[:, 1], color="#36c")
    a.set_aspect("equal")
    a.set_title("blue_block from above [m]")
    b.plot(np.arange(len(P)) * 0.1, P[:, 2], color="#36c")
    b.axhline(top, color="k", lw=0.8, ls="--")
    b.set_title("its height over time [m, s]")
    fig.tight_layout()
    fig.savefig(out / "result.png", dpi=100)
    plt.close(fig)
    print(f"wrote {out / 'result.png'}")


if __name__ == "__main__":
    main()
