"""The README and docs/ say what the code does: the schema page is the models', the example cell loads,
every link to a file of the repository points at one."""
import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README, ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md"))]


def test_the_cell_schema_page_is_the_one_the_models_generate():
    from cobotplan.config.schema_doc import schema_page

    assert (ROOT / "docs" / "cell-schema.md").read_text() == schema_page(), "run `make docs` and commit the page"


def test_the_schema_page_names_every_key_of_the_cell():
    from cobotplan.config.cell_schema import CellConfig

    page = (ROOT / "docs" / "cell-schema.md").read_text()
    assert all(f"| `{key}` |" in page for key in CellConfig.model_fields)


def test_the_readme_example_cell_is_a_valid_cell(tmp_path):
    from cobotplan.model.cell import load_cell

    text = README.read_text()
    block = re.search(r"## The cell file.*?```yaml\n(.*?)```", text, re.S)
    assert block, "the README's cell section has no yaml example"
    cell_file = tmp_path / "cell.yaml"
    cell_file.write_text(block.group(1))
    cell = load_cell(cell_file)
    assert [m.name for m in cell.moves] == ["A1-2", "A2-3"]   # as its comment says
    assert yaml.safe_load(block.group(1))["robot"]["arm"] == {"urdf": "kinova_gen3"}


def test_every_link_to_a_repository_file_points_at_one():
    broken = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" in target:
                continue
            if not (page.parent / target).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken


def test_the_readme_is_short_enough_to_read():
    """The README is for users; the depth goes in docs/ (at most about 250 lines)."""
    assert len(README.read_text().splitlines()) <= 260
