"""Tutorial 2: plan a grounded instruction with Drake, simulate it, judge it, and look at it.

What you will learn:
  - `planning.planner.plan(world, constraints)`: trajectory optimisation over
    the robot's base and arm that satisfies the grounded constraint set,
  - `execution.simulate(scene, plan_result, meshcat=...)`: the robot's PD
    controllers track the plan in a SAP MultibodyPlant while the objects are
    free bodies; the run is recorded (base, gripper, objects, distances),
  - `execution.judge(recording, constraints, scene)`: SPEC section 4 applied to
    the simulated motion, constraint by constraint, with margins,
  - saving a self-contained Meshcat replay (open it in a browser, offline) and a
    top-down plot with the goal region (`viz.plot_run`).
  `execution.run_constraints` does plan + simulate + judge in one call (it is what
  `drake-dcg run` uses); this tutorial takes the steps one at a time.

Run it:
    python tutorials/02_plan_and_simulate.py
    python tutorials/02_plan_and_simulate.py --out /tmp/t2 && xdg-open /tmp/t2/replay.html
    python tutorials/02_plan_and_simulate.py --test    # what the test suite runs

It writes, under --out (default ./tutorial_out/02): replay.html (Meshcat
replay), plot.png (top-down plot) and run.json (the `drake-dcg run --json` object).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_dcg.execution import judge, recording_from_plan, simulate
from drake_dcg.inference import load_model
from drake_dcg.planning.planner import PlannerOptions, plan
from drake_dcg.resources import default_model_dir, default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.regions import draw_goal_region
from drake_dcg.viz import frame_scene, new_meshcat, plot_run
from drake_dcg.world import WorldModel

INSTRUCTION = "move near the red box and the blue crate"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Plan, simulate and judge an instruction in the default scene.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (shorter settling)")
    ap.add_argument("--out", default="tutorial_out/02", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    settle_s = 0.3 if args.test else 0.5  # how long the motion is watched after the plan ends

    scene = load_scene(default_scene_path())
    world = WorldModel.from_scene(scene)
    model = load_model(default_model_dir())

    # 1. Ground: words -> constraint set (tutorial 1 shows this in detail).
    grounding = model.ground(INSTRUCTION, world)
    constraints = [c for c, _ in grounding.constraints]
    print(f"Instruction: '{INSTRUCTION}'")
    print(f"Grounded to {len(constraints)} constraints:")
    for c in constraints:
        print(f"  - {c.describe()}")

    # 2. Plan: every constraint becomes part of a Drake trajectory optimisation.
    options = PlannerOptions(settle_s=settle_s)
    result = plan(world, constraints, options=options)
    if not result.success:
        raise SystemExit(f"no admissible plan: {result.message}")
    print(f"\nPlanned a {result.duration_s:.2f} s motion in {result.solve_s:.2f} s of solving "
          f"({len(result.joint_names)} joints: {', '.join(result.joint_names[:3])}, ...).")
    print("Worst margins of the planned motion (>= 0 means the constraint holds on the plan):")
    for text, margin in result.check.items():
        print(f"  {margin:+.3f}  {text}")

    # 3. Simulate: track the plan in physics, with Meshcat recording for a replay.
    meshcat = new_meshcat()  # a Meshcat server, without Drake's "listening" INFO line
    draw_goal_region(meshcat, world, constraints)  # shade where the base may end, on the replay's floor
    recording = simulate(scene, result, settle_s=settle_s, meshcat=meshcat, constraints=constraints)
    frame_scene(meshcat, world, constraints)  # the replay opens on the robot and its goal region
    html = out / "replay.html"
    html.write_text(meshcat.StaticHtml(), encoding="utf-8")
    x, y, yaw = recording.base[-1]
    print(f"\nSimulated {recording.t[-1]:.2f} s of motion ({len(recording)} samples) in "
          f"{recording.real_time_s:.2f} s of wall time; the base ended at ({x:.2f}, {y:.2f}), yaw {yaw:.2f}.")

    # 4. Judge the simulated motion, not the plan: physics may differ from the plan.
    verdict = judge(recording, constraints, scene)
    print("Judged against SPEC section 4:")
    for v in verdict.verdicts:
        print(f"  {'holds' if v.holds else 'BROKEN':6s} margin {v.margin:+.3f} (worst at t={v.at_s:.2f} s)  "
              f"{v.constraint.describe()}")
    print(f"satisfied: {verdict.satisfied}")

    # 5. Save the SPEC section 6 run JSON and the top-down plot.
    trajectory = recording.to_json(20.0)
    run = {**grounding.to_json(world), "plan": result.to_json(), "trajectory": trajectory,
           "satisfied": verdict.satisfied}
    (out / "run.json").write_text(json.dumps(run, indent=2) + "\n", encoding="utf-8")
    png = plot_run(scene, constraints, trajectory, out / "plot.png", title=f"'{INSTRUCTION}'")
    print(f"\nwrote {html} (open it in a browser: press play to watch the run; green floor: the goal region)")
    print(f"wrote {png} (green: where the base satisfies both 'near' constraints; line: the base path)")
    print(f"wrote {out / 'run.json'}")

    if not args.test:
        # The plan alone, sampled without physics (what `drake-dcg run --no-sim` judges).
        planned = judge(recording_from_plan(scene, result, settle_s=settle_s), constraints, scene)
        print(f"\nFor comparison, the planned motion without physics: satisfied {planned.satisfied}.")


if __name__ == "__main__":
    main()
