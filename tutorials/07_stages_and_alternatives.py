"""Tutorial 7: stages and alternatives (SPEC 8.2, 8.3) in a Drake diagram, with a moving object.

What you will learn:
  - how a staged set looks: "first go to the red box, then face the blue crate,
    then go to any box except the red one" is three stages, each explicit
    constraint carrying its `stage`; "any box except the red one" makes two
    alternative sets (the green box, or the blue crate), each a whole set,
  - `systems.ConstraintSpec.of(..., alternatives=...)`: the typed value the
    `ConstraintPlanner` takes; it plans every alternative, executes the one
    whose planned motion is shortest and says so on its `status` port
    (`PlannerStatus.chosen`, `.stage`, `.state`),
  - that the planner follows the stages (stage k's goal at its end t_k, its
    path constraints from t_(k-1) to t_k) and re-plans the current stage while
    the blue crate glides at 0.4 m/s (it is faced where it is at t_2),
  - judging each stage at its own time (`execution.judge(..., stage_ends)`) and
    the plot with the goal regions numbered by stage, the other alternative
    hatched (`viz.plot_stages`).
  The sets come from the shipped model (`inference.alternatives.ground_instruction`),
  as `drake-dcg ground` prints them; `staged_set` below builds the same sets by hand,
  and the script checks that the two agree.

Run it:
    python tutorials/07_stages_and_alternatives.py
    python tutorials/07_stages_and_alternatives.py --test   # what the test suite runs

It writes, under --out (default ./tutorial_out/07): plot.png, replay.html and run.json.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import MeshcatVisualizer
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from drake_dcg.execution import Recording, judge
from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.resources import default_model_dir, scene_path
from drake_dcg.scene.build import add_scene_to_builder
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints
from drake_dcg.systems import ConstraintPlanner, ConstraintSpec, advance_until_done, make_simulator
from drake_dcg.regions import draw_stage_goal_regions
from drake_dcg.viz import frame_scene, new_meshcat, plot_stages
from drake_dcg.world import WorldModel

INSTRUCTION = "first go to the red box, then face the blue crate, then go to any box except the red one"


def staged_set(scene, last_box: str) -> list[Constraint]:
    """One alternative: the three stages, ending near `last_box`, plus the implicit constraints."""
    explicit = [Constraint("proximity", "base", "red_box", stage=1),
                Constraint("orientation", "base", "blue_crate", stage=2),
                Constraint("proximity", "base", last_box, stage=3)]
    return with_implicit_constraints(explicit, scene.names)


def world_at(world: WorldModel, samples: dict, t: float) -> WorldModel:
    """The world with every object where the samples had it at time t (a stage's end)."""
    from dataclasses import replace

    i = int(np.argmin(np.abs(np.asarray(samples["t"]) - t)))
    return replace(world, objects=tuple(replace(o, pose=tuple(samples["objects"][o.name][i])) for o in world.objects))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Stages and alternatives in a Drake diagram.")
    ap.add_argument("--test", action="store_true", help="what the test suite runs (the same, it is short)")
    ap.add_argument("--out", default="tutorial_out/07", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = load_scene(scene_path("moving"))  # the blue crate glides at (0, 0.4) m/s
    grounding = ground_instruction(load_model(default_model_dir()), INSTRUCTION, WorldModel.from_scene(scene)).answered()
    alternatives = [[c for c, _ in alt] for alt in grounding.alternatives]
    boxes = [o.name for o in scene.objects if o.type == "box" and o.name != "red_box"]
    by_hand = {frozenset(staged_set(scene, name)) for name in boxes}
    assert {frozenset(a) for a in alternatives} == by_hand, "the model's sets differ from the hand-built ones"
    print("grounded by the shipped model (the same sets as built by hand)")
    spec = ConstraintSpec.of([], INSTRUCTION, alternatives=alternatives)
    print(f"'{INSTRUCTION}'\n{len(spec.sets)} alternatives of {spec.stages} stages:")
    for i, alt in enumerate(spec.sets, 1):
        print(f" alternative {i}:")
        for c in alt:
            if not c.is_implicit_collision:
                print(f"   {c.describe()}")

    # -- The diagram: the scene, the planner fed the spec, a visualizer ----------------------------
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=1.0,
                                             follow_moving=False)
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(spec)))
    builder.Connect(source.get_output_port(), planner.constraints_input)
    meshcat = new_meshcat()  # a Meshcat server, without Drake's "listening" INFO line
    visualizer = MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()
    simulator = make_simulator(diagram, parts)  # the crate already glides
    context = simulator.get_mutable_context()
    plant, plant_context = parts.plant, parts.plant.GetMyContextFromRoot(context)
    planner_context = planner.GetMyContextFromRoot(context)

    samples = {"t": [], "base": [], "gripper": [], "objects": {o.name: [] for o in scene.objects}}
    stage_seen = []

    def sample(_=None) -> None:
        X_WB = plant.GetFrameByName("base").CalcPoseInWorld(plant_context)
        samples["t"].append(context.get_time())
        samples["base"].append([*X_WB.translation()[:2], X_WB.rotation().ToRollPitchYaw().yaw_angle()])
        samples["gripper"].append(list(plant.GetFrameByName("gripper").CalcPoseInWorld(plant_context).translation()))
        for o in scene.objects:
            X_WO = plant.EvalBodyPoseInWorld(plant_context, parts.object_body(o.name))
            samples["objects"][o.name].append([*X_WO.translation()[:2], X_WO.rotation().ToRollPitchYaw().yaw_angle()])
        status = planner.status_output.Eval(planner_context)
        if not stage_seen or stage_seen[-1][1] != status.stage:
            stage_seen.append((context.get_time(), status.stage))

    visualizer.StartRecording()
    sample()
    status = advance_until_done(simulator, planner, cap_s=40.0, step_s=0.05, on_step=sample)
    visualizer.StopRecording()
    visualizer.PublishRecording()

    state = planner.planner_state(planner_context)
    print("\nWhat planning each alternative gave:")
    for o in state.outcomes:
        what = f"planned, {o['duration_s']:.2f} s" if o["planned"] else f"not planned: {o['message']}"
        print(f"  alternative {o['index'] + 1}: {what}{'   <- executed' if o['index'] == status.chosen else ''}")
    print(f"planner status: {status.state}, {status.replans} replans")
    print("stages as the status port reported them: " + ", ".join(f"stage {k} from t={t:.2f} s" for t, k in stage_seen if k))

    # -- Judge each stage at its own end, the objects where they were then -----------------------
    t_last = samples["t"][-1]
    ends = planner.stage_end_times(planner_context, t_last)
    recording = Recording(t=np.array(samples["t"]), base=np.array(samples["base"]), gripper=np.array(samples["gripper"]),
                          objects={n: np.array(p) for n, p in samples["objects"].items()}, stage_ends=ends)
    chosen = state.constraints
    explicit = [c for c in chosen if not c.is_implicit_collision]  # contact needs the plant's distances
    verdict = judge(recording, explicit, scene)
    print(f"stage ends t_k: {', '.join(f'{t:.2f}' for t in ends)} s")
    for v in verdict.verdicts:
        print(f"  stage {v.constraint.stage}: {v.constraint.describe()}: {'holds' if v.holds else 'BROKEN'} "
              f"(margin {v.margin:+.3f} at t={v.at_s:.2f} s)")
    crate_moved = math.dist(samples["objects"]["blue_crate"][0][:2], samples["objects"]["blue_crate"][-1][:2])
    print(f"the blue crate glided {crate_moved:.2f} m; every stage satisfied: {verdict.satisfied}")

    trajectory = recording.to_json(hz=20.0)
    others = [alt for i, alt in enumerate(spec.sets) if i != status.chosen]
    png = plot_stages(scene, chosen, trajectory, out / "plot.png", others=others,
                      title="three stages (numbered), the other alternative hatched")
    # The replay: each stage's goal region on the floor (objects where they were at that stage's
    # end: the crate has moved), the camera on the robot and every alternative's goals.
    world = WorldModel.from_scene(scene)
    drawn = draw_stage_goal_regions(meshcat, [world_at(world, samples, t) for t in ends], chosen)
    frame_scene(meshcat, world, chosen, others)
    html = out / "replay.html"
    html.write_text(meshcat.StaticHtml(), encoding="utf-8")
    print(f"the replay shades {len(drawn)} goal region(s) on the floor: {', '.join(drawn)}")
    (out / "run.json").write_text(json.dumps({
        "instruction": INSTRUCTION, "alternatives": [[c.to_dict() for c in alt] for alt in spec.sets],
        "chosen": status.chosen, "alternative_plans": state.outcomes,
        "constraints": [c.to_dict() for c in chosen], "trajectory": trajectory,
        "satisfied": verdict.satisfied}, indent=1))
    print(f"\nwrote {png}\nwrote {html}\nwrote {out / 'run.json'}")


if __name__ == "__main__":
    main()
