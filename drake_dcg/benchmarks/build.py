"""How long building the Drake plants takes (not a test).

Prints median wall times (ms) and each as a ratio of parsing one SDF file
(`Parser.AddModels(file)` of the robot), the cost the cached strings avoid.
The planning plant is rebuilt whenever objects move, so its time for a
5-object scene is the number that matters (target <= 30 ms).

    drake-dcg bench build [--repeats N]
"""
from __future__ import annotations

import argparse
import statistics
import time

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_dcg.resources import register_package
from drake_dcg.scene.build import add_scene_to_builder, build_planning_plant, build_simulation
from drake_dcg.scene.models import robot_sdf_path, robot_sdf_text
from drake_dcg.scene.sampler import sample_scene


def _median_ms(fn, repeats: int) -> float:
    fn()  # warm caches (SDF text, lexicon, first-parse costs)
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15, help="timed runs of each build (default 15; the median is printed)")
    args = ap.parse_args(argv)
    scene = sample_scene(0, 5, robot_pose=(0.0, 0.0, 0.0))

    def parse_file(robot="mobile_manipulator"):
        plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.0)
        parser = Parser(plant)
        register_package(parser.package_map())
        parser.AddModels(str(robot_sdf_path(robot)))

    def parse_string(robot="mobile_manipulator"):
        plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.0)
        Parser(plant).AddModelsFromString(robot_sdf_text(robot), "sdf")

    def planning(robot="mobile_manipulator"):
        build_planning_plant(robot, scene.objects, scene.robot_pose)

    def simulation_parts():
        add_scene_to_builder(DiagramBuilder(), scene)

    def simulation_diagram():
        diagram, _ = build_simulation(scene)
        diagram.CreateDefaultContext()

    base = _median_ms(parse_file, args.repeats)
    rows = [
        ("parse robot SDF file (baseline)", base),
        ("parse robot SDF cached string", _median_ms(parse_string, args.repeats)),
        ("planning plant, 5 objects (mobile_manipulator)", _median_ms(planning, args.repeats)),
        ("planning plant, 5 objects (youbot)", _median_ms(lambda: planning("youbot"), args.repeats)),
        ("simulation plant, 5 objects (add_scene_to_builder)", _median_ms(simulation_parts, args.repeats)),
        ("simulation diagram + context, 5 objects", _median_ms(simulation_diagram, args.repeats)),
    ]
    print(f"median of {args.repeats} runs")
    for label, ms in rows:
        print(f"  {label:<52s} {ms:7.1f} ms   {ms / base:5.2f} x file parse")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
