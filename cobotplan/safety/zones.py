"""Speed zones beside the coworker: each safety area's collaboration rule as a cap on the tool's speed.

The cap at a point applies within the rule's zone_m of the area (its surface, not its margin): PFL's speed for its
body region (the robot's effective mass from the arm's links and the item), SSM's for the point's separation.
Where SSM's separation is gone even at rest, the cap is the floor speed: the plan crawls there (ZONE_FLOOR_M_S), and
the safety report says so.
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.geometry.shapes import KeepOuts, Role, Shape

ZONE_FLOOR_M_S = 1e-3   # as the joints' caps' floor: a cap never stops the motion


@dataclass(frozen=True)
class ZoneSpeeds:
    """Per point: the tool speed cap [m/s] (inf outside every zone), the area that set it (-1: none), and the
    point's distance to each ruled area [m] (points, areas)."""

    cap_m_s: np.ndarray
    area: np.ndarray
    distance_m: np.ndarray
    areas: tuple[Shape, ...]


def rule_cap(rule, distance_m, mass_kg: float):
    """The cap [m/s] of a point distance_m from a ruled area (within its zone): the rule's speed, never under
    the floor."""
    return np.maximum(rule.speed(np.maximum(distance_m, 0.0), mass_kg), ZONE_FLOOR_M_S)


def ruled_areas(shapes: tuple[Shape, ...]) -> tuple[Shape, ...]:
    return tuple(s for s in shapes if s.role is Role.SAFETY_AREA and s.collaboration is not None)


def robot_mass_kg(arm, item) -> float:
    """m_R (ISO/TS 15066 A.3.2): half the moving links' mass (the URDF's inertials) plus the item's."""
    from cobotplan.safety.iso15066 import robot_effective_mass

    return robot_effective_mass(float(np.sum(arm.inertias[:, 0])), float(item.mass_kg) if item is not None else 0.0)


def zone_speeds(shapes: tuple[Shape, ...], points: np.ndarray, mass_kg: float) -> ZoneSpeeds | None:
    """The caps at points (rows: xyz) from every ruled safety area in shapes; None: no area has a rule."""
    areas = ruled_areas(shapes)
    if not areas:
        return None
    points = np.ascontiguousarray(np.atleast_2d(points), float)
    distance = np.column_stack([KeepOuts((a,)).clearance(points, exact=True) + a.margin for a in areas])
    caps = np.full(distance.shape, np.inf)
    for k, a in enumerate(areas):
        inside = distance[:, k] <= a.collaboration.zone_m
        caps[inside, k] = rule_cap(a.collaboration, distance[inside, k], mass_kg)
    which = np.where(np.isfinite(caps.min(axis=1)), np.argmin(caps, axis=1), -1)
    return ZoneSpeeds(caps.min(axis=1), which, distance, areas)
