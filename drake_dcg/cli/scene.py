"""`drake-dcg scene`: load and validate a scene, print what the robot sees."""
from __future__ import annotations

from drake_dcg.cli.common import EXIT_OK, RAW, ROBOTS, check_output_path, load_scene, refuse_overwriting, scene_file, write_json


def cmd_scene(args) -> int:
    from drake_dcg.scene.graspability import graspability
    from drake_dcg.world import WorldModel

    check_output_path(args.json, "--json")
    refuse_overwriting({"--json": args.json}, {"scene file": scene_file(args.scene)})
    scene = load_scene(args.scene, args.robot)
    world = WorldModel.from_scene(scene)
    grasp = graspability(scene)
    if args.json:
        write_json({"scene": scene.to_dict(),
                    "graspable": {n: {"graspable": not ps, "reasons": [{"kind": p.kind, "refusal": p.refusal,
                                                                        "message": p.message} for p in ps]}
                                  for n, ps in grasp.items()}}, args.json)
        if args.json == "-":
            return EXIT_OK
    from drake_dcg.scene.robots import capabilities

    x, y, yaw = scene.robot_pose
    cap = capabilities(scene.robot)
    print(f"scene {scene.source}")
    print(f"robot {scene.robot} at x={x:.2f} y={y:.2f} yaw={yaw:.2f}; workspace x [{scene.workspace[0]:g}, "
          f"{scene.workspace[1]:g}] y [{scene.workspace[2]:g}, {scene.workspace[3]:g}]")
    print(f"  its gripper opens {cap.gripper_opening_m:.2f} m, it lifts {cap.payload_kg:.2f} kg, it reaches "
          f"surfaces up to {cap.reach_top_m:.2f} m high")
    print(f"{len(scene.objects)} objects:")
    from drake_dcg.naming import ways_to_call

    called = ways_to_call(world)
    for o in scene.objects:
        moving = f", moving at ({o.velocity[0]:.2f}, {o.velocity[1]:.2f}) m/s" if o.moving else ""
        resting = f", on {o.rests_on} (z {o.z:.2f} m)" if o.rests_on else ""
        print(f"  {o.name:16s} {o.color or '-':7s} {o.type:7s} size {o.size[0]:.2f}x{o.size[1]:.2f}x{o.size[2]:.2f}"
              f" at ({o.pose[0]:.2f}, {o.pose[1]:.2f}) yaw {o.pose[2]:.2f}{resting}, "
              f"{world.distance_from_robot(o.name):.2f} m away{moving}")
        if called.get(o.name):  # SPEC 8.4: what each object can be called
            print(f"  {'':16s} can be called: {', '.join(called[o.name])}")
        on_it = scene.resting_on(o.name)
        if on_it:  # SPEC 9.8: what rests on what
            print(f"  {'':16s} holds: {', '.join(on_it)}")
        problems = grasp[o.name]
        if problems:
            print(f"  {'':16s} cannot pick up: {problems[0].message}")
            for p in problems[1:]:
                print(f"  {'':16s}   and {p.message}")
        else:
            print(f"  {'':16s} can pick up ({o.mass:.2f} kg)")
    return EXIT_OK


def register(sub) -> None:
    p = sub.add_parser("scene", help="load and validate a scene, print what the robot sees and what it can pick up",
                       formatter_class=RAW,
                       epilog="examples:\n  drake-dcg scene\n  drake-dcg scene sdf/scenes/kitchen.yaml\n"
                              "  drake-dcg scene yard --json -")
    p.add_argument("scene", nargs="?", help="scene YAML file or shipped scene name (default: the default scene)")
    p.add_argument("--robot", choices=ROBOTS, help="validate for this robot instead of the scene's `robot:`")
    p.add_argument("--json", metavar="F", help="also write the validated scene as JSON ('-' for stdout)")
    p.set_defaults(func=cmd_scene)
