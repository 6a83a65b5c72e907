"""Cache keys: the same inputs give the same key; other code or another seed never does."""
from cobotplan.batch import tasks
from cobotplan.model.cell import load_cell

CELL = load_cell("configs/paper_cell.yaml")


def _keys(seed=1):
    return [t.key for t in tasks.tasks_for(CELL, seed)]


def test_keys_are_stable_and_distinct_per_move():
    keys = _keys()
    assert keys == _keys()
    assert len(set(keys)) == len(keys)


def test_edited_source_or_another_seed_changes_every_key(monkeypatch):
    before = _keys()
    assert set(_keys(seed=2)).isdisjoint(before)
    monkeypatch.setattr(tasks, "source_digest", lambda: "edited")
    assert set(_keys()).isdisjoint(before)
