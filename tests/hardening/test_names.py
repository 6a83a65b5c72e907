"""Names become file and folder names: anything but an identifier is refused before anything is written."""
import pytest

from hardening.common import MINI, invoke, mini_cell, refused, tree

BAD_NAMES = ["../../../x", "/abs/path/x", "a/b", ".", "..", ".hidden", "-dash", "x" * 65, "a\x00b", "a,b",
             "a\nb", "spaced name", "ü"]


def _with_name(where: str, name: str) -> dict:
    if where == "cell":
        return {"name": name}
    if where == "sequence":
        return {"sequences": [dict(MINI["sequences"][0], name=name)]}
    if where == "move":
        moves = [dict(MINI["sequences"][0]["moves"][0], name=name)]
        return {"sequences": [dict(MINI["sequences"][0], moves=moves)]}
    points = dict(MINI["points"], **{name: [0.4, 0.4, 0.3]})
    return {"points": points}


@pytest.mark.parametrize("where", ["cell", "sequence", "move", "point"])
@pytest.mark.parametrize("name", BAD_NAMES, ids=repr)
def test_a_name_that_is_not_an_identifier_is_refused_and_nothing_is_written(tmp_path, where, name):
    cell = mini_cell(tmp_path, **_with_name(where, name))
    before = tree(tmp_path)
    for command in (["check", cell], ["optimize", cell, "-o", tmp_path / "out", "--no-figures"]):
        refused(invoke(*command), "must be a name")
    assert tree(tmp_path) == before


def test_a_generated_move_name_longer_than_64_characters_is_refused(tmp_path):
    seq = dict(MINI["sequences"][0], name="s" * 62)  # the first move would be s...s1-2: 66 characters
    refused(invoke("check", mini_cell(tmp_path, sequences=[seq])), "set the move's name")


def test_a_binary_name_is_refused(tmp_path):
    path = tmp_path / "cell.yaml"
    path.write_text(mini_cell(tmp_path, name="x").read_text().replace("name: x", "name: !!binary aGVsbG8="))
    refused(invoke("check", path), "name")


def test_names_at_the_limits_of_the_rule_are_accepted(tmp_path):
    seq = dict(MINI["sequences"][0], name="Seq_1.a-b")
    assert invoke("check", mini_cell(tmp_path, name="c" * 64, sequences=[seq])).exit_code == 0
