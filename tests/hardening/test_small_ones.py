"""The small defects of issue 40's class 10: floats written without a dot, and report.md's tables."""
import json

from hardening.common import MINI, invoke, mini_cell, refused


def test_a_float_without_a_dot_is_a_number_in_every_yaml(tmp_path):
    """PyYAML (YAML 1.1) reads 5e-06 as a string; users write floats that way, and JSON reads them so."""
    from cobotplan.config.loading import load_yaml

    f = tmp_path / "n.yaml"
    f.write_text("a: 5e-06\nb: 1E3\nc: -2e+2\nd: 5\ne: '5e-06'\nf: e5\n")
    assert load_yaml(f) == {"a": 5e-06, "b": 1000.0, "c": -200.0, "d": 5, "e": "5e-06", "f": "e5"}
    limits = tmp_path / "limits.yaml"
    limits.write_text("v_max: 1e-1\nchord_error: 5e-06\n")
    (tmp_path / "p.csv").write_text("x,y,z\n0,0,0.2\n0.1,0,0.2\n0.2,0.1,0.2\n")
    res = invoke("profile", tmp_path / "p.csv", "--through", "--limits", limits, "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.output)["limits"]["chord_error"] == 5e-06
    cell = mini_cell(tmp_path, limits={"chord_error": 5e-06})
    cell.write_text(cell.read_text().replace("5.0e-06", "5e-06"))
    assert "5e-06" in cell.read_text()
    assert invoke("check", cell).exit_code == 0


def test_report_md_tables_have_as_many_columns_in_every_row(tmp_path):
    """One sequence, or a method without a sequence: the header, its separator and every row agree."""
    for sequences in ([MINI["sequences"][0]],
                      [MINI["sequences"][0], {"name": "T", "moves": [{"start": "R", "end": "P"}]}]):
        out = tmp_path / f"out{len(sequences)}"
        cell = mini_cell(tmp_path, filename=f"c{len(sequences)}.yaml", sequences=sequences)
        assert invoke("optimize", cell, "-o", out, "--no-figures").exit_code == 0
        tables, block = [], []
        for line in (out / "report.md").read_text().splitlines() + [""]:
            if line.startswith("|"):
                block.append(line)
            elif block:
                tables.append(block)
                block = []
        assert len(tables) >= 2
        for table in tables:
            widths = {line.count("|") - line.count("\\|") for line in table}
            assert len(widths) == 1, table


def test_a_path_out_of_the_arm_s_reach_is_named_so_not_as_a_joint_s_acceleration(tmp_path):
    import yaml

    from tests.arm.common import ARM_MINI

    cell = tmp_path / "arm.yaml"
    cell.write_text(yaml.safe_dump(ARM_MINI))
    (tmp_path / "far.csv").write_text("x,y,z\n0.5,0,0.3\n0.8,0.2,0.3\n1.1,0.3,0.3\n")
    for output in ((), ("-o", tmp_path / "o.csv")):
        line = refused(invoke("profile", tmp_path / "far.csv", "--through", "--arm", cell, *output), "--arm",
                       "leaves the arm's reach")
        assert "acceleration" not in line
    assert not (tmp_path / "o.csv").exists()
