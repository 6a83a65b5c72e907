"""The small defects of issue 40's class 10: floats written without a dot, and report.md's tables."""
import json

import numpy as np
import pytest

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


def test_absurd_joint_limits_are_refused_before_any_work(tmp_path):
    """joint_acceleration_limit: 1e-300 planned for a minute, then reported the moves arm-infeasible.
    Joint limits that no motion of a move fits in a trajectory's setpoints are bad input, named."""
    import yaml

    from tests.arm.common import ARM_MINI

    for name in ("joint_speed_scale", "joint_acceleration_scale", "joint_acceleration_limit"):
        arm = {**ARM_MINI["robot"]["arm"], name: 1e-300}
        cell = tmp_path / f"{name}.yaml"
        cell.write_text(yaml.safe_dump({**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": arm}}))
        for command in (("optimize", cell, "-o", tmp_path / name), ("check", cell)):
            refused(invoke(*command), f"robot.arm.{name}", "1e-300", "setpoints")
        assert not (tmp_path / name).exists()


def test_the_joint_time_floor_is_below_every_planned_move(tmp_path):
    """The floor is a true lower bound: the arm mini cell's planned moves take longer than it says any
    motion could. (A run at a hundredth of the acceleration limits, where the joints bind, costs 20 s; the
    floor's own scaling with the limits is checked without one.)"""
    import yaml

    from cobotplan.arm.reach import joint_time_floor
    from cobotplan.model.cell import load_cell
    from tests.arm.common import ARM_MINI

    for scale in (1.0,):
        arm = {**ARM_MINI["robot"]["arm"], "joint_acceleration_scale": scale}
        path = tmp_path / f"cell{scale}.yaml"
        path.write_text(yaml.safe_dump({**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": arm}}))
        out = tmp_path / f"out{scale}"
        assert invoke("optimize", path, "-o", out, "--no-figures").exit_code == 0
        cell = load_cell(path)
        moves = json.loads((out / "summary.json").read_text())["moves"]
        for move in cell.moves:
            floor = joint_time_floor(cell.arm, float(np.linalg.norm(move.end - move.start)))
            assert 0.0 < floor.seconds < moves[move.name]["time_s"], (scale, move.name, floor)

    slower = {**ARM_MINI["robot"]["arm"], "joint_acceleration_scale": 0.01}
    path.write_text(yaml.safe_dump({**ARM_MINI, "robot": {**ARM_MINI["robot"], "arm": slower}}))
    slow_arm = load_cell(path).arm
    for move in cell.moves:   # bound by acceleration: a hundredth of it, ten times the floor
        d = float(np.linalg.norm(move.end - move.start))
        assert joint_time_floor(slow_arm, d).seconds == pytest.approx(10 * joint_time_floor(cell.arm, d).seconds)


def test_profile_arm_keeps_the_tool_out_of_the_cell_s_robot_keep_outs_and_inside_its_bounds(tmp_path):
    """`profile --arm` checked the links but not the tool's own path against what `optimize` applies: the
    robot's keep-out around its base and the cell's bounds. Both paths below were written."""
    import yaml

    from tests.arm.common import ARM_MINI

    cases = {
        "robot keep-out": ({"robot": {**ARM_MINI["robot"], "min_distance": 0.5}}, "0.5,0,0.3\n0.0,0.5,0.3\n"),
        "outside the bounds": ({"bounds": {"x": [-1.0, 0.55]}}, "0.5,0,0.3\n0.6,0.15,0.3\n0.45,0.3,0.25\n"),
    }
    for needle, (change, rows) in cases.items():
        cell, csv, out = tmp_path / "cell.yaml", tmp_path / "path.csv", tmp_path / "o.csv"
        cell.write_text(yaml.safe_dump({**ARM_MINI, **change}))
        csv.write_text("x,y,z\n" + rows)
        refused(invoke("profile", csv, "--through", "--arm", cell, "-o", out), "-o", needle, "nothing written")
        assert not out.exists()
        res = invoke("profile", csv, "--through", "--arm", cell, "--json")
        assert res.exit_code == 1 and json.loads(res.output)["verified"] is False, res.output


def test_compare_and_verify_agree_on_a_colliding_manual_route(tmp_path):
    """compare printed "verify: passed" (a colliding manual route is a reported failure, not a defect)
    while `verify` failed the same folder on that route's file. Both now take it as reported; a baseline
    reported feasible whose file fails still fails both."""
    import yaml

    from cobotplan.output.files import read_table

    blocker = {"shape": "box", "name": "blocker", "min": [0.2, 0.2, 0.0], "max": [0.3, 0.3, 0.6], "margin": 0.01}
    cell = tmp_path / "cell.yaml"
    cell.write_text(yaml.safe_dump({**MINI, "obstacles": [blocker]}))
    out = tmp_path / "out"
    res = invoke("compare", cell, "-o", out, "--no-figures")
    assert res.exit_code == 0 and "verify: passed" in res.output, res.output
    compared = json.loads((out / "compare" / "summary.json").read_text())
    assert compared["failed_baselines"] == ["compare/trajectories/manual/S1-2.csv"]
    checked = invoke("verify", out)
    assert checked.exit_code == 0 and "S1-2 (manual)" in checked.output, checked.output

    clear = out / "compare" / "trajectories" / "manual" / "S2-3.csv"   # reported feasible: its file must pass
    rows = clear.read_text().splitlines()
    table = read_table(clear, ("t", "x"))
    middle = len(table["t"]) // 2 + 1
    fields = rows[middle].split(",")
    fields[1] = repr(float(fields[1]) + 0.01)
    rows[middle] = ",".join(fields)
    clear.write_text("\n".join(rows) + "\n")
    assert invoke("verify", out).exit_code == 1
