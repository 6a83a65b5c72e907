"""The paper's published figures that reports are compared with (../shared/paper/table2.csv, table3.csv)."""

from cobotplan.output.layout import Method

# Table 2's moves: a cell made of exactly these reproduces the paper's cycle, and only then are its figures shown
TABLE2_MOVES = frozenset([f"A{i}-{i + 1}" for i in range(1, 7)] + [f"B{i}-{i + 1}" for i in range(1, 7)])

CYCLE_S = {Method.OPTIMAL: 117.2, Method.MANUAL: 132.1, Method.RRTSTAR: 276.0}
REDUCTION_PCT = {Method.MANUAL: 11.28, Method.RRTSTAR: 57.5}  # optimal cycle shorter than ... by


def reproduces(move_names) -> bool:
    """Does a cell with these moves stand for the paper's (so that its cycle compares with the paper's)?"""
    return frozenset(move_names) == TABLE2_MOVES


def cycle_comparison() -> str:
    """The paper's optimal and manual cycles in words, for summaries."""
    return (f"{CYCLE_S['optimal']} s optimal vs {CYCLE_S['manual']} s manual, "
            f"{REDUCTION_PCT['manual']} % shorter")

# Table 3, item "none": max |v| [mm/s], |a| [mm/s^2], |j| [mm/s^3] and their smoothness S, measured on a Kinova Gen3.
TABLE3 = {
    ("max", "rectangular"): (114.83, 2460.26, 110573.93),
    ("max", "trapezoidal"): (100.89, 317.13, 23448.88),
    ("max", "scurve"): (73.61, 217.92, 14414.42),
    ("S", "rectangular"): (0.56, 24.05, 1779.74),
    ("S", "trapezoidal"): (0.14, 8.30, 746.28),
    ("S", "scurve"): (0.09, 6.08, 558.27),
}
