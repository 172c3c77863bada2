"""Tutorial 3: put the language grounder and the constraint planner into your own Drake diagram.

What you will learn:
  - the three lines that add language to a simulated station built with a
    `DiagramBuilder`:
        grounder = LanguageGrounder.AddToBuilder(builder=builder, model=model, parts=parts, scene=scene)
        planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=0.5)
        builder.Connect(grounder.constraints_output, planner.constraints_input)
    (`parts` is what `scene.build.add_scene_to_builder` returns: the plant, the
    robot, the objects; use your own station the same way),
  - that the instruction is an abstract string input port you feed like any
    other (`FixValue`, or a system that listens to a user),
  - that grounding and planning run in Drake events, so a moving object is
    re-predicted and the motion replanned while the simulation runs: the
    robot ends near the blue crate although the crate glides at 0.4 m/s,
  - what the diagram tells you: the planner's `status` port (planning,
    tracking, done, or failed with the reason; the active stage) and the
    grounder's `error` port; `make_simulator` starts the moving objects
    gliding, `advance_until_done` runs until the planner says the motion is over,
  - how to record a Meshcat replay and read poses from the plant's context.

Run it:
    python tutorials/03_compose_in_a_diagram.py
    python tutorials/03_compose_in_a_diagram.py --test   # what the test suite runs

It writes, under --out (default ./tutorial_out/03): replay.html and plot.png.
"""
from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from pydrake.geometry import MeshcatVisualizer
from pydrake.systems.framework import DiagramBuilder

from drake_dcg.geometry import rect_distance
from drake_dcg.inference import load_model
from drake_dcg.regions import draw_goal_region
from drake_dcg.resources import default_model_dir, scene_path
from drake_dcg.scene.build import add_scene_to_builder
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import PROXIMITY_BASE_ACTIVE_M
from drake_dcg.systems import ConstraintPlanner, LanguageGrounder, advance_until_done, make_simulator
from drake_dcg.viz import frame_scene, new_meshcat, plot_run
from drake_dcg.world import WorldModel

INSTRUCTION = "go to the blue crate"
TARGET = "blue_crate"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Compose LanguageGrounder and ConstraintPlanner in a diagram.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (no second instruction)")
    ap.add_argument("--out", default="tutorial_out/03", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = load_scene(scene_path("moving"))  # the blue crate glides at (0, 0.4) m/s
    crate = scene.object(TARGET)
    print(f"Scene {Path(scene.source).name}: {TARGET} starts at ({crate.pose[0]:.1f}, {crate.pose[1]:.1f}) "
          f"and moves at ({crate.velocity[0]:.1f}, {crate.velocity[1]:.1f}) m/s.")
    model = load_model(default_model_dir())

    # -- Your station: a plant with the scene, plus whatever else you add ---------------------
    builder = DiagramBuilder()
    parts = add_scene_to_builder(builder, scene)

    # -- The three lines: words -> constraints -> desired robot state --------------------------
    grounder = LanguageGrounder.AddToBuilder(builder=builder, model=model, parts=parts, scene=scene)
    planner = ConstraintPlanner.AddToBuilder(builder=builder, parts=parts, scene=scene, replan_period=0.5)
    builder.Connect(grounder.constraints_output, planner.constraints_input)

    # The instruction is an input of the diagram; a visualizer records the run.
    builder.ExportInput(grounder.instruction_input, "instruction")
    meshcat = new_meshcat()  # a Meshcat server, without Drake's "listening" INFO line
    visualizer = MeshcatVisualizer.AddToBuilder(builder, parts.scene_graph, meshcat)
    diagram = builder.Build()

    simulator = make_simulator(diagram, parts)  # the moving crate already glides
    context = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(context, INSTRUCTION)
    plant = parts.plant
    plant_context = plant.GetMyContextFromRoot(context)
    planner_context = planner.GetMyContextFromRoot(context)
    grounder_context = grounder.GetMyContextFromRoot(context)

    trajectory = {"t": [], "base": [], "objects": {o.name: [] for o in scene.objects}}

    def sample() -> None:
        """Read the base and object poses from the plant (for the plot)."""
        X_WB = plant.GetFrameByName("base").CalcPoseInWorld(plant_context)
        yaw = X_WB.rotation().ToRollPitchYaw().yaw_angle()
        trajectory["t"].append(context.get_time())
        trajectory["base"].append([*X_WB.translation()[:2], yaw])
        for o in scene.objects:
            X_WO = plant.EvalBodyPoseInWorld(plant_context, parts.object_body(o.name))
            trajectory["objects"][o.name].append([*X_WO.translation()[:2],
                                                  X_WO.rotation().ToRollPitchYaw().yaw_angle()])

    def run_until_done(cap_s: float):
        """Advance until the planner says the motion is over (it keeps replanning while the crate
        moves), plus 0.5 s, sampling as it goes; returns the planner's status."""
        status = advance_until_done(simulator, planner, settle_s=0.5, cap_s=cap_s, on_step=lambda _: sample())
        print(f"planner status: {status.state} (stage {status.stage} of {status.stages}, "
              f"{status.replans} replans){': ' + status.message if status.failed else ''}")
        return status

    visualizer.StartRecording()
    simulator.Initialize()
    sample()
    simulator.AdvanceTo(0.2)  # the grounder and the planner run in their first events
    spec = grounder.constraints_output.Eval(grounder_context)
    print(f"\nThe grounder turned '{spec.instruction}' into:")
    for c, p in zip(spec.constraints, spec.probabilities):
        print(f"  p={p:.3f}  {c.describe()}")
    error = grounder.error_output.Eval(grounder_context)  # "" when the words were understood
    print(f"grounder error: {error or 'none'}")
    print(f"planner status now: {planner.status_output.Eval(planner_context).state}")
    # The crate never stops in this scene, so the planner would follow it to the workspace's edge:
    # watch it for a while (the status then still says "tracking").
    run_until_done(cap_s=8.0 if args.test else 16.0)

    state = planner.planner_state(planner_context)
    print(f"\nThe planner planned {state.plans} times while the crate moved (replanning every 0.5 s):")
    for t, ok, solve_s in state.history:
        print(f"  t={t:5.2f} s  {'ok    ' if ok else 'failed'} solved in {solve_s:.2f} s")
    X_WB = plant.GetFrameByName("base").CalcPoseInWorld(plant_context).translation()
    X_WC = plant.EvalBodyPoseInWorld(plant_context, parts.object_body(TARGET)).translation()
    d = float(rect_distance(X_WB[:2], (X_WC[0], X_WC[1], 0.0), crate.size[:2]))
    moved = ((X_WC[0] - crate.pose[0]) ** 2 + (X_WC[1] - crate.pose[1]) ** 2) ** 0.5
    near = d <= PROXIMITY_BASE_ACTIVE_M
    print(f"\nAt t={context.get_time():.2f} s the crate is at ({X_WC[0]:.2f}, {X_WC[1]:.2f}), {moved:.2f} m from "
          f"where it started;")
    print(f"the base is at ({X_WB[0]:.2f}, {X_WB[1]:.2f}), {d:.2f} m from the crate's footprint "
          f"(the 'near' threshold is {PROXIMITY_BASE_ACTIVE_M} m).")
    print(f"robot ends near the moving target: {near}")
    # The first leg, drawn with the objects where they were when it ended.
    n1 = len(trajectory["t"])
    first_leg = {"t": trajectory["t"][:n1], "base": trajectory["base"][:n1],
                 "objects": {k: v[:n1] for k, v in trajectory["objects"].items()}}
    scene_at_end = scene.with_objects(replace(o, pose=tuple(first_leg["objects"][o.name][-1]))
                                      for o in scene.objects)

    if not args.test:
        # A new instruction on the same running diagram: the grounder notices the change.
        second = "go to the green box"
        diagram.GetInputPort("instruction").FixValue(context, second)
        simulator.AdvanceTo(context.get_time() + 0.2)
        run_until_done(cap_s=context.get_time() + 20.0)
        X_WB = plant.GetFrameByName("base").CalcPoseInWorld(plant_context).translation()
        green = scene.object("green_box")
        d2 = float(rect_distance(X_WB[:2], green.pose, green.size[:2]))
        print(f"\nThen '{second}': the base ended {d2:.2f} m from the green box.")

    visualizer.StopRecording()
    visualizer.PublishRecording()
    world_at_end = WorldModel.from_scene(scene_at_end)
    draw_goal_region(meshcat, world_at_end, list(spec.constraints))  # shaded on the floor, round the crate at the end
    frame_scene(meshcat, world_at_end, list(spec.constraints))  # open on robot and crate
    html = out / "replay.html"
    html.write_text(meshcat.StaticHtml(), encoding="utf-8")
    png = plot_run(scene_at_end, list(spec.constraints), first_leg, out / "plot.png",
                   title=f"'{INSTRUCTION}' with a moving crate (grey dashes: where it came from)")
    print(f"\nwrote {html}\nwrote {png} (the green goal region is drawn around the crate where it ended, in both)")


if __name__ == "__main__":
    main()
