"""Which cells are compared with the paper's figures: only one made of Table 2's twelve moves."""
from cobotplan.model.cell import load_cell
from cobotplan.output import paper


def test_the_paper_cell_reproduces_the_paper_and_a_part_or_another_cell_does_not():
    names = [m.name for m in load_cell("configs/paper_cell.yaml").moves]
    assert paper.reproduces(names)
    assert not paper.reproduces(names[:2])
    assert not paper.reproduces(names + ["C1-2"])
    assert not paper.reproduces(m.name for m in load_cell("configs/zoo/u_detour.yaml").moves)
