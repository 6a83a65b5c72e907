"""safety.md and safety.csv: per move and safety area, the closest approach of the links and the tool, the speed
inside the collaboration zone against its cap and rule, and the self-collision margin; with the formulas, the
parameter values and the clauses of ISO/TS 15066 a risk assessment can cite."""
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.geometry.shapes import KeepOuts
from cobotplan.output.files import write_atomic
from cobotplan.output.layout import ResultsLayout
from cobotplan.output.report import fmt_value, rows_csv

CLOSEST_WITHIN_M = 1e-4   # closest_link_m is the least over the setpoints to within this

SAFETY_COLUMNS = ("move", "area", "closest_link_m", "closest_tool_m", "peak_speed_in_zone_m_s", "cap_m_s", "rule",
                  "min_self_clearance_m", "link_in_zone", "link_speed_in_zone_m_s", "link_cap_m_s")


@dataclass(frozen=True)
class SafetyRow:
    move: str
    area: str
    closest_link_m: float        # any link's least distance to the area's surface over the setpoints [m]
    closest_tool_m: float        # the tool point's [m]
    peak_speed_in_zone_m_s: float   # the tool's fastest within the zone (nan: never in it, or no rule)
    cap_m_s: float               # the lowest cap where it was in the zone
    rule: str                    # pfl (<region>), ssm, none, or inactive (the move's sequence does not name it)
    min_self_clearance_m: float
    # where a link comes nearer the area than the tool within the zone, at the step its nearest point comes
    # closest to its cap: the link, that point's speed and the cap ("", nan, nan: no link does)
    link_in_zone: str = ""
    link_speed_in_zone_m_s: float = math.nan
    link_cap_m_s: float = math.nan

    def cell(self, column: str):
        return getattr(self, column)


def safety_rows(cell, plans) -> list[SafetyRow]:
    """A row per planned move (with an arm) and safety area of the cell."""
    from cobotplan.arm.clearance import link_clearance
    from cobotplan.arm.zone_links import link_zone_steps
    from cobotplan.safety.zones import robot_mass_kg, zone_speeds

    moves = {m.name: m for m in cell.moves}
    rows = []
    for plan in plans:
        move = moves.get(plan.move)
        if move is None or plan.best is None or plan.arm is None:
            continue
        traj, joints = plan.best.trajectory, plan.arm.joints
        active = {s.name for s in move.keepouts.shapes}
        for area in cell.safety_areas:
            links = link_clearance(move.arm, joints, (area,), least_within_m=CLOSEST_WITHIN_M)
            tool = float(np.min(KeepOuts((area,)).clearance(traj.xyz, exact=True))) + area.margin
            peak = cap = link_speed = link_cap = math.nan
            rule, link = "none", ""
            if area.name not in active:
                rule = "inactive"
            elif area.collaboration is not None:
                rule = area.collaboration.name
                mass = robot_mass_kg(move.arm, move.item)
                zones = zone_speeds((area,), traj.xyz, mass)
                inside = np.isfinite(zones.cap_m_s)
                if inside.any():
                    speed = np.r_[0.0, np.linalg.norm(np.diff(traj.xyz, axis=0), axis=1) / np.diff(traj.t)]
                    peak, cap = float(speed[inside].max()), float(zones.cap_m_s[inside].min())
                steps = link_zone_steps(move.arm, joints, traj.xyz, (area,), mass)
                if steps is not None and np.isfinite(steps.cap_m_s).any():
                    point_speed = steps.displacement_m / np.diff(traj.t)
                    k = int(np.argmax(point_speed / steps.cap_m_s))
                    link, link_speed, link_cap = str(steps.link[k]), float(point_speed[k]), float(steps.cap_m_s[k])
            rows.append(SafetyRow(move.name, area.name, links.min_clearance_m + area.margin, tool, peak, cap, rule,
                                  plan.arm.report.min_self_clearance_m, link, link_speed, link_cap))
    return rows


def _rules(cell) -> list[str]:
    """What each ruled area's cap is, with its formula and values."""
    from cobotplan.safety.iso15066 import Mode, pfl_speed
    from cobotplan.safety.zones import robot_mass_kg

    lines = []
    for area in cell.safety_areas:
        rule = area.collaboration
        if rule is None:
            lines.append(f"- **{area.name}**: no collaboration rule; a keep-out only (margin {area.margin:g} m).")
            continue
        if rule.mode is Mode.PFL:
            r = rule.region
            masses = sorted({round(robot_mass_kg(m.arm, m.item), 6) for m in cell.moves if m.arm is not None})
            caps = ", ".join(f"{pfl_speed(r, m):.4g} m/s at m_R = {m:g} kg" for m in masses)
            lines.append(f"- **{area.name}**: PFL within {rule.zone_m:g} m, body region {r.name}: F = {r.force_n:g} N, "
                         f"k = {r.stiffness_n_per_m:g} N/m, m_H = {r.mass_kg:g} kg; v = F / sqrt(mu k): {caps}.")
        else:
            p = rule.separation
            lines.append(f"- **{area.name}**: SSM within {rule.zone_m:g} m: v_h = {p.human_speed_m_s:g} m/s, "
                         f"T_r = {p.reaction_time_s:g} s, T_s = {p.stopping_time_s:g} s, C = {p.intrusion_m:g} m, "
                         f"Z_d + Z_r = {p.uncertainty_m:g} m; S_p at rest = {p.at_rest_m:.4g} m (nearer, the "
                         f"plan crawls at the floor speed: a protective stop is what the standard asks there).")
    return lines


def _markdown(cell, rows: list[SafetyRow]) -> str:
    arm = cell.arm
    pairs = arm.self_pairs
    lines = [f"# {cell.name}: safety beside the coworker", "",
             "Figures from the written setpoints. Distances are to each area's surface (its margin not taken off); "
             "speeds are the tool point's, the link columns' the nearest point of a link nearer the area than the tool.", "",
             "## The rules (ISO/TS 15066:2016)", "",
             "- Power and force limiting (clause 5.5.5, Annex A): v = F / sqrt(mu k), mu = (1/m_H + 1/m_R)^-1, "
             "m_R = M / 2 + m_L (A.3.2: half the moving links' mass, from the URDF, plus the item's). F is the "
             "permissible transient force: twice Table A.2's quasi-static value.",
             "- Speed and separation monitoring (clause 5.5.4): S_p = v_h (T_r + T_s) + v_r T_r + B + C + Z_d + Z_r, "
             "with the stopping distance B = v_r T_s / 2; the cap is the v_r at which S_p equals the point's "
             "distance to the area.",
             "- The cap applies within zone_m of the area to the tool's speed, and to the speed of the nearest point "
             "of a link nearer the area than the tool (its cap at its own distance); verify checks both at every "
             "setpoint.",
             "", *_rules(cell), "",
             "## Self-collision", "",
             f"{len(pairs.pairs)} link pairs judged at every setpoint ({pairs.disabled} left out: {pairs.source}; "
             f"adjacent links are never judged), margin {pairs.margin_m:g} m.", "",
             "## Per move and area", "",
             "| " + " | ".join(SAFETY_COLUMNS) + " |", "|" + "---|" * len(SAFETY_COLUMNS)]
    for r in rows:
        lines.append("| " + " | ".join(str(fmt_value(r.cell(c))) for c in SAFETY_COLUMNS) + " |")
    return "\n".join(lines) + "\n"


def write_safety(out: Path, cell, plans) -> list[SafetyRow]:
    """safety.csv and safety.md beside the report (a cell with an arm; without one, nothing)."""
    if cell.arm is None:
        return []
    layout = ResultsLayout(out)
    rows = safety_rows(cell, plans)
    write_atomic(layout.safety_csv, rows_csv(SAFETY_COLUMNS, rows))
    write_atomic(layout.safety_md, _markdown(cell, rows))
    return rows
