"""The paper's published figures that reports are compared with (../shared/paper/table2.csv, table3.csv)."""

CYCLE_S = {"optimal": 117.2, "manual": 132.1, "rrtstar": 276.0}
REDUCTION_PCT = {"manual": 11.28, "rrtstar": 57.5}  # optimal cycle shorter than ... by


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
