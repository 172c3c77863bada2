"""`drake-dcg shell`: type instructions, see groundings, execute them from the
state the last motion left."""
from __future__ import annotations

import argparse
import sys

from drake_dcg.cli.common import EXIT_OK, MODEL_HELP, RAW, ROBOTS, bad_input_types, load_model, load_scene
from drake_dcg.cli.language import print_grounding

SHELL_HELP = """\
Type an instruction to ground it. Where several readings fit, the shell asks which
one: answer with its number or words of it ("2", "the red one", "your left"); "never
mind" drops the question. The shell remembers the conversation: "it", "that one" and
"the other one" refer to the last turn's objects, "again" repeats the last instruction,
"go back" returns to where the last motion started. Commands:
  :run          plan, simulate and execute the last grounded instruction
  :auto on|off  execute every instruction right after grounding it
  :scene        what the robot sees now
  :history      the instructions so far
  :help         this text
  :quit         leave (also Ctrl-D)"""


def _advance_scene(scene, trajectory: dict):
    """The scene at the end of an executed motion: robot and objects where they ended."""
    from dataclasses import replace

    if not trajectory or not trajectory.get("base"):
        return scene
    objects = []
    for o in scene.objects:
        poses = (trajectory.get("objects") or {}).get(o.name)
        objects.append(replace(o, pose=tuple(poses[-1])) if poses else o)
    return replace(scene, robot_pose=tuple(trajectory["base"][-1]), objects=tuple(objects))


def cmd_shell(args) -> int:
    from drake_dcg.world import WorldModel

    model = load_model(args.model)  # first: the scene may name a type only the model's lexicon holds
    scene = load_scene(args.scene, args.robot)
    from drake_dcg.inference.dialogue import Dialogue

    history: list[str] = []
    dialogue = Dialogue(model)  # SPEC 9.7: questions, answers and the conversation's memory
    last = None  # (constraints, start pose for "go back" or None)
    auto = args.execute
    interactive = sys.stdin.isatty()
    if interactive:
        try:
            import readline  # noqa: F401 - arrow keys recall earlier lines in input()
        except ImportError:  # pragma: no cover - not on every platform
            pass
    print(f"drake-dcg shell on {scene.source} ({len(scene.objects)} objects). :help for commands.")
    while True:
        if interactive:
            try:
                line = input("dcg> ")
            except EOFError:
                break
        else:
            line = sys.stdin.readline()
            if not line:
                break
        line = line.strip()
        if not line:
            continue
        if line in (":quit", ":q", ":exit"):
            break
        if line == ":help":
            print(SHELL_HELP)
            continue
        if line == ":history":
            for i, h in enumerate(history, 1):
                print(f"{i:3d}  {h}")
            continue
        if line == ":scene":
            _print_scene(scene)
            continue
        if line.startswith(":auto"):
            choice = line[len(":auto"):].strip()
            if choice not in ("on", "off"):
                print("say :auto on or :auto off")
                continue
            auto = choice == "on"
            print(f"auto-execute {auto and 'on' or 'off'}")
            continue
        try:
            if line == ":run":
                if last is None:
                    print("nothing grounded yet: type an instruction first")
                    continue
                scene = _execute(scene, *last, dialogue)
                continue
            if line.startswith(":"):
                print(f"unknown command {line}; :help lists them")
                continue
            history.append(line)
            world = WorldModel.from_scene(scene)
            turn = dialogue.turn(line, world)  # SPEC 9.4-9.7 through the front end, with the memory
            if turn.kind == "question":
                from drake_dcg.inference.front_end import notes

                for note in notes(turn.grounding):  # corrections made before asking
                    print(note)
                print(f"question: {turn.message}")
                print("  (answer with a number or words of an option; 'never mind' drops the question)")
                continue
            if turn.message:
                print(turn.message)
            if turn.grounding is None:
                continue
            print_grounding(argparse.Namespace(quiet=False, json=None), turn.grounding, world)
            last = ([c for c, _ in turn.grounding.constraints], turn.start_pose)
            if auto:
                scene = _execute(scene, *last, dialogue)
        except Exception as e:  # noqa: BLE001 - only bad input is survivable; the rest re-raises
            if not isinstance(e, bad_input_types()):
                raise
            print(f"error: {e}")
    return EXIT_OK


def _print_scene(scene) -> None:
    from drake_dcg.world import WorldModel

    world = WorldModel.from_scene(scene)
    x, y, yaw = scene.robot_pose
    print(f"robot at ({x:.2f}, {y:.2f}) yaw {yaw:.2f}")
    for o in scene.objects:
        print(f"  {o.name:16s} at ({o.pose[0]:.2f}, {o.pose[1]:.2f}), {world.distance_from_robot(o.name):.2f} m away")


def _execute(scene, constraints, start_pose=None, dialogue=None):
    """Plan and simulate from the robot's pose now; the pose carries over to the next turn."""
    from drake_dcg.execution import run_constraints

    outcome = run_constraints(scene, constraints, simulate_motion=True, start_pose=start_pose)
    if dialogue is not None and start_pose is None:
        dialogue.moved(scene.robot_pose)  # "go back" returns here
    result = outcome.to_json()
    plan = result.get("plan", {})
    if not plan.get("success"):
        print(f"no admissible plan: {plan.get('message', 'solver failed')}")
        return scene
    print(f"executed: {plan.get('duration_s', 0):.2f} s motion; every constraint satisfied: "
          f"{'yes' if result.get('satisfied') else 'NO'}")
    return _advance_scene(scene, result.get("trajectory"))


def register(sub) -> None:
    p = sub.add_parser("shell", help="interactive: type instructions, see groundings, execute them",
                       formatter_class=RAW,
                       epilog="examples:\n  drake-dcg shell\n  drake-dcg shell --scene kitchen --execute\n"
                              "  printf 'go to the red box\\n:run\\n' | drake-dcg shell")
    p.add_argument("--scene", help="scene YAML file or shipped scene name")
    p.add_argument("--model", help=MODEL_HELP)
    p.add_argument("--robot", choices=ROBOTS, help="the robot to use instead of the scene's `robot:`")
    p.add_argument("--execute", action="store_true", help="execute each instruction from the current state")
    p.set_defaults(func=cmd_shell)
