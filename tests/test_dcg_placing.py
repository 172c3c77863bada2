"""SPEC 9.8's on(X, Y) and proximity(X, Y) with the object placed as parent, as variables of the
DCG (issue 20): only for objects the gripper can take and the landmarks the words can name, pruned
to the pairs a verb phrase's children grounded, and grounded by the shipped model alone (no rule
layer) from a put verb phrase."""
import numpy as np
import pytest

from drake_dcg import features as F
from drake_dcg.inference.examples import phrase_from_bracketed
from drake_dcg.inference.pruning import candidate_rows
from drake_dcg.inference.space import SpaceConfig, SymbolSpace, placement_candidates
from drake_dcg.lexicon import load_lexicon
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

KITCHEN = "tests/data/cases/scenes/m_kitchen.yaml"
PUT_ON_SHELF = "(S (VP (VB put) (NP (DT the) (JJ blue) (NN brick)) (PP (IN on) (NP (DT the) (NN shelf)))))"
CUP_BY_CAN = "(S (VP (VB place) (NP (DT the) (JJ red) (NN cup)) (PP (JJ next) (TO to) (NP (DT the) (NN can)))))"


@pytest.fixture(scope="module")
def world():
    return WorldModel.from_scene(load_scene(KITCHEN))

# the model fixture: tests/conftest.py


def _infos(bracketed: str):
    return F.analyse(phrase_from_bracketed(bracketed), F.WordClasses(load_lexicon()))


def _explicit(g):
    return {c for c, _ in g.constraints if not c.is_implicit_collision}


def test_object_parent_variables_only_for_the_graspable_and_the_named(world):
    placed = placement_candidates(_infos(PUT_ON_SHELF), world)
    assert placed == (("blue_block",), ("black_shelf",))
    space = SymbolSpace.from_world(world, None, (), placed)
    block = space.variables[space.n_plain:]
    assert set(block) == {("on", "blue_block", "black_shelf", "terminal"),
                          ("proximity", "blue_block", "black_shelf", "terminal")}
    assert space.var_active_only[space.n_plain:].all()  # never inverted
    # a tree with no put-like verb phrase (an object and a place) adds none
    go = _infos("(S (VP (VB go) (PP (TO to) (NP (DT the) (NN shelf)))))")
    assert placement_candidates(go, world) == ((), ())
    assert SymbolSpace.from_world(world, None, (), placement_candidates(go, world)).var_parent is None
    # "put the red box on the shelf": the box is too wide to pick up, so no variable places it
    box = _infos("(S (VP (VB put) (NP (DT the) (JJ red) (NN box)) (PP (IN on) (NP (DT the) (NN shelf)))))")
    assert placement_candidates(box, world) == ((), ())


def test_a_saved_space_without_object_parents_stays_so():
    d = SpaceConfig().to_dict()
    del d["object_signatures"]
    assert SpaceConfig.from_dict(d).object_signatures == ()
    assert SpaceConfig.from_dict(SpaceConfig().to_dict()) == SpaceConfig()


def _big_scene(n_blocks: int):
    """A shelf and n_blocks graspable blocks of every colour on the floor, plus as many boxes."""
    colors = ["red", "blue", "green", "yellow", "orange", "purple", "white", "black"]
    objs = [{"name": "black_shelf", "type": "shelf", "color": "black", "pose": [0.0, 3.0, 0.0]}]
    for i in range(n_blocks):
        c = colors[i % len(colors)]
        objs.append({"name": f"{c}_block_{i}", "type": "block", "color": c, "pose": [0.4 * i - 10, -2.0, 0.0]})
        objs.append({"name": f"{c}_box_{i}", "type": "box", "color": c, "pose": [0.6 * i - 10, -5.0, 0.0]})
    return WorldModel.from_scene(parse_scene({"workspace": [-20, 20, -20, 20], "objects": objs}, "big"))


def test_the_verb_phrase_evaluates_a_linear_number_of_object_parent_variables():
    """Doubling the scene roughly doubles the candidates the words allow (all blue blocks), and the
    verb phrase keeps only the pairs its object and place phrases grounded: one pair per signature."""
    infos = _infos(PUT_ON_SHELF)
    sizes = []
    for n in (8, 16, 32):
        world = _big_scene(n)
        space = SymbolSpace.from_world(world, None, (), placement_candidates(infos, world))
        wf = F.WorldFeatures.from_world(world, space.config.region_relations)
        block = len(space.variables) - space.n_plain
        sizes.append(block)
        assert block == 2 * (n // 8)  # (blue blocks) x (the shelf) x 2 signatures
        vp = next(i for i in infos if i.kind == "VP")
        objs = np.zeros(len(space.objects), bool)
        blue = [k for k, nm in enumerate(world.names) if nm.startswith("blue_block")][0]
        objs[blue] = True
        place = np.zeros(space.n_scene, bool)
        place[world.names.index("black_shelf")] = True
        keep = candidate_rows(vp, (objs, set(), np.zeros(len(space.variables), np.int64), True), space, wf, place)
        kept_block = np.flatnonzero(keep[space.n_plain:])
        assert {space.variables[space.n_plain + k][:3] for k in kept_block} <= {
            ("on", world.names[blue], "black_shelf"), ("proximity", world.names[blue], "black_shelf")}
        assert keep[space.n_plain:].sum() <= 2
    assert sizes[2] == 4 * sizes[0]  # linear in the scene (4x the objects), not quadratic (16x)


def test_the_dcg_alone_grounds_a_put_on_a_shelf(world, model):
    """No rule layer: the shipped model's own verb-phrase factor reads "put the blue block on the
    shelf" (in a scene with blocks "block" is the lexicon's "brick", SPEC 9.8) as on(blue_block,
    black_shelf); the parse is given, as the parser refuses a put verb with an object."""
    g = model.ground("put the blue block on the shelf", world, parses=[phrase_from_bracketed(PUT_ON_SHELF)])
    assert _explicit(g) == {Constraint("on", "blue_block", "black_shelf", "terminal", "active")}
    vp = next(p for p in g.phrases if p.label == "VP")
    assert [s for s, _ in vp.symbols] == [Constraint("on", "blue_block", "black_shelf", "terminal", "active")]
    # the object placed gets no implicit contact constraint (SPEC 9.8)
    assert Constraint("contact", "robot", "blue_block", "path", "inverted") not in {c for c, _ in g.constraints}


def test_the_dcg_alone_grounds_an_object_placed_next_to_another(world, model):
    g = model.ground("place the red cup next to the can", world, parses=[phrase_from_bracketed(CUP_BY_CAN)])
    assert _explicit(g) == {Constraint("proximity", "red_cup", "green_can", "terminal", "active")}


def test_navigation_keeps_its_grounding(world, model):
    """A put of the gripper is a robot part's proximity, never an object placed."""
    tree = "(S (VP (VB put) (NP (PRP$ your) (NN gripper)) (PP (IN near) (NP (DT the) (JJ red) (NN cup)))))"
    g = model.ground("put your gripper near the red cup", world, parses=[phrase_from_bracketed(tree)])
    assert _explicit(g) == {Constraint("proximity", "gripper", "red_cup", "terminal", "active")}


def test_the_front_end_takes_a_put_stage_from_the_dcg(world, model):
    """`understand` (what `drake-dcg ground` runs): the implicit pick-up stage, then the DCG's own
    on(blue_block, black_shelf), said to come from the DCG (`placed_by`)."""
    from drake_dcg.inference.front_end import understand

    g = understand(model, "put the blue block on the shelf", world)
    staged = {c for c in g.constraint_set if not c.is_implicit_collision}
    assert staged == {Constraint("holding", "gripper", "blue_block", "terminal", "active", stage=1),
                      Constraint("on", "blue_block", "black_shelf", "terminal", "active", stage=2)}
    assert g.extra.get("placed_by") == ["dcg"]
    # "it" after a pick-up is the held object; the DCG grounds the put with it
    g = understand(model, "pick up the red cup and put it next to the can", world)
    assert Constraint("proximity", "red_cup", "green_can", "terminal", "active", stage=2) in g.constraint_set
    assert g.extra.get("placed_by") == ["dcg"]


def test_the_floor_stays_the_rules(world, model):
    """The floor is no symbol of the DCG (no lexicon noun): on(X, floor) is the rule's reading."""
    from drake_dcg.inference.front_end import understand

    g = understand(model, "put the red cup on the floor", world)
    assert Constraint("on", "red_cup", "floor", "terminal", "active", stage=2) in g.constraint_set
    assert g.extra.get("placed_by") == ["rule"]


def test_sets_alone_learns_a_plain_pick_and_place_file(tmp_path):
    """Issue 20: a case file of pick-and-place instructions with their sets and no phrase annotations
    (corpus C's lines stripped) trains from the sets alone, every line explained, and the model
    answers a put in a scene it never saw with its set."""
    import json

    from drake_dcg.corpus.generator import generate_examples
    from drake_dcg.corpus.training import is_question_or_refusal, strip_annotations, train
    from drake_dcg.inference.front_end import understand

    lines = [r for r in generate_examples("C", n=8, workers=1, progress=False) if not is_question_or_refusal(r)
             and r["template"] in ("pick", "put_on", "put_near", "bring")]
    train_lines = [strip_annotations(r) for r in lines if r["meta"]["scene_index"] < 6]
    path = tmp_path / "pick_and_place.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in train_lines), encoding="utf-8")
    model = train(path, None, split="all", held_out=False, progress=False)  # refuses any unexplained line
    assert model.training_method_["unexplained"] == 0 and model.training_method_["unaligned"] == len(train_lines)
    held = [r for r in lines if r["meta"]["scene_index"] >= 6 and r["template"] == "put_on"]
    assert held
    from drake_dcg.corpus.io import load_examples

    right = 0
    for ex in load_examples(tmp_path, held):
        g = understand(model, ex.instruction, WorldModel.from_scene(ex.scene))
        right += set(g.constraint_set) == set(ex.constraints)
    assert right >= len(held) - 1, (right, len(held))
