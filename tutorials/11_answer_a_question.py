"""Tutorial 11: answer the robot's question inside a running simulation (SPEC 9.7).

What you will learn:
  - that an instruction fitting several readings ("go to the cone" in a yard with two cones)
    is not refused: the `LanguageGrounder`'s `question` output port holds the question (its
    `text` and numbered `options`, each an answer phrase and its constraint set), and the
    robot plans nothing while it waits;
  - that the grounder's optional `answer` input port takes the answer, a number ("2") or words
    of an option ("the one on your right"), and the simulation goes on with that reading;
  - that the diagram of `build_language_diagram` exports both ports as "question" and "answer".

Run it:
    python tutorials/11_answer_a_question.py
    python tutorials/11_answer_a_question.py --test   # what the test suite runs

It writes nothing under --out (default ./tutorial_out/11); the output is printed.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from drake_dcg.inference import load_model
from drake_dcg.resources import default_model_dir, scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.systems import advance_until_done, build_language_diagram

INSTRUCTION = "go to the cone"
ANSWER = "the one on your right"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Answer a question inside a running simulation.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite")
    ap.add_argument("--out", default="tutorial_out/11", help="folder for the files written (none)")
    args = ap.parse_args(argv)
    Path(args.out).mkdir(parents=True, exist_ok=True)

    scene = load_scene(scene_path("yard"))  # two orange cones
    diagram, handles = build_language_diagram(scene, load_model(default_model_dir()))
    simulator = handles.make_simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("instruction").FixValue(context, INSTRUCTION)

    # The grounder asks; the planner waits (nothing to plan).
    simulator.AdvanceTo(0.2)
    question = diagram.GetOutputPort("question").Eval(context)
    print(f'"{INSTRUCTION}" -> question: {question.text}')
    print(f"planner while it waits: {handles.status(context).state} ({handles.status(context).message})")

    # The answer arrives on its port; the grounder grounds that reading and the robot moves.
    diagram.GetInputPort("answer").FixValue(context, ANSWER)
    status = advance_until_done(simulator, handles.planner, cap_s=30.0 if args.test else 60.0)
    goal = [c.describe() for c in diagram.GetOutputPort("constraints").Eval(context).constraints
            if c.relation == "proximity"]
    print(f'answer "{ANSWER}" -> {"; ".join(goal)}')
    print(f"question now: {diagram.GetOutputPort('question').Eval(context).text or '(none)'}")
    x, y = handles.parts.plant.GetPositions(handles.parts.plant.GetMyContextFromRoot(context),
                                            handles.parts.robot_instance)[:2]
    print(f"planner: {status.state} ({status.message}); the base ended at ({x:.2f}, {y:.2f})")


if __name__ == "__main__":
    main()
