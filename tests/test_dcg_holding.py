"""SPEC 9.8's holding(gripper, X) as a variable of the DCG's symbol space: only for what the gripper
can take, only active; the rule layer reads a pick-up the DCG grounds as a pick-up stage."""
import json

import numpy as np
import pytest

from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.inference.pruning import PRUNED_LOGP, candidate_rows
from drake_dcg.inference.space import SpaceConfig, SymbolSpace
from drake_dcg.resources import models_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint
from drake_dcg.world import WorldModel

KITCHEN = "tests/data/cases/scenes/m_kitchen.yaml"


@pytest.fixture(scope="module")
def world():
    return WorldModel.from_scene(load_scene(KITCHEN))


@pytest.fixture(scope="module")
def model():
    return load_model(models_dir() / "default")


def _holding(space):
    return [i for i, v in enumerate(space.variables) if v[0] == "holding"]


def test_holding_variables_exist_only_for_what_the_gripper_can_take(world):
    space = SymbolSpace.from_world(world)
    assert ("holding", "gripper", "terminal") in space.config.signatures
    allowed = {space.variables[i][2] for i in _holding(space) if space.var_allowed[i]}
    assert {"red_cup", "blue_block", "green_can", "yellow_block"} <= allowed
    assert not allowed & {"wood_table", "black_shelf", "red_box", "yellow_chair"}  # too wide, too heavy
    assert all(space.var_active_only[i] for i in _holding(space))
    assert not space.var_active_only[[i for i, v in enumerate(space.variables) if v[0] != "holding"]].any()


def test_a_space_without_holding_has_no_masks(world):
    space = SymbolSpace.from_world(world, SpaceConfig.paper())
    assert space.var_allowed is None and space.var_active_only is None


def test_pruning_never_keeps_holding_a_table(world):
    from drake_dcg import features as F

    space = SymbolSpace.from_world(world)
    wf = F.WorldFeatures.from_world(world, space.config.region_relations)

    class Info:
        kind = "VP"

    n = space.n_scene
    objs = np.zeros(len(space.objects), bool)
    objs[list(space.object_names).index("wood_table")] = True  # "snag the table": its NP grounded the table
    keep = candidate_rows(Info(), (objs, set(), np.zeros(len(space.variables), np.int64), True), space, wf)
    table_holding = space.variable_index(("holding", "gripper", "wood_table", "terminal"))
    table_near = space.variable_index(("proximity", "base", "wood_table", "terminal"))
    assert keep[table_near] and not keep[table_holding]
    nothing = candidate_rows(Info(), (np.zeros(len(space.objects), bool), set(),
                                      np.zeros(len(space.variables), np.int64), False), space, wf)
    assert nothing is not None and not nothing[table_holding] and nothing[table_near]
    assert n == len(world.names)


def test_the_vp_factor_never_inverts_holding_nor_holds_the_untakeable(world):
    from drake_dcg.inference.dcg import _mask_impossible

    space = SymbolSpace.from_world(world)
    S = np.zeros((len(space.variables), 3))
    _mask_impossible(S, None, space)
    cup = space.variable_index(("holding", "gripper", "red_cup", "terminal"))
    table = space.variable_index(("holding", "gripper", "wood_table", "terminal"))
    assert S[cup, 1] == 0.0 and S[cup, 2] == PRUNED_LOGP
    assert S[table, 1] == PRUNED_LOGP and S[table, 2] == PRUNED_LOGP
    with pytest.raises(ValueError):  # what the mask protects: an inverted holding is no SPEC 9.8 constraint
        space.constraint(cup, 2)
    assert space.constraint(cup, 1) == Constraint("holding", "gripper", "red_cup", "terminal", "active")


def test_the_shipped_model_carries_holding_and_loads(model):
    doc = json.loads((models_dir() / "default" / "model.json").read_text())
    assert doc["space"]["relation_parents"]["holding"] == ["gripper"]
    assert any(t.startswith("holding|gripper|terminal") for t in doc["templates"]["VP"])
    assert model.space_config.signatures[-2:] == (("holding", "gripper", "terminal"),
                                                  ("holding", "gripper", "path"))


def test_a_model_file_with_an_unknown_relation_is_still_refused(tmp_path):
    from drake_dcg.factors import ModelFormatError

    src = models_dir() / "default"
    for f in ("model.json", "weights.npz"):
        (tmp_path / f).write_bytes((src / f).read_bytes())
    doc = json.loads((tmp_path / "model.json").read_text())
    doc["space"]["relation_parents"]["lifting"] = ["gripper"]
    (tmp_path / "model.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFormatError, match="unknown relation 'lifting'"):
        load_model(tmp_path)


def test_leave_it_on_after_a_pick_up_is_a_put(model, world):
    g = ground_instruction(model, "grab the red cup and then leave it on the black shelf", world).answered()
    explicit = sorted((c.relation, c.stage) for c in g.constraint_set if not c.is_implicit_collision)
    assert explicit == [("holding", 1), ("on", 2)]


@pytest.mark.parametrize("verb", ["pop", "set", "stick"])
def test_a_put_verb_after_a_full_stop_starts_a_stage(model, world, verb):
    g = ground_instruction(model, f"take the red cup. now {verb} it on the black shelf", world).answered()
    on = [c for c in g.constraint_set if c.relation == "on"]
    assert on == [Constraint("on", "red_cup", "black_shelf", "terminal", "active", stage=2)]
