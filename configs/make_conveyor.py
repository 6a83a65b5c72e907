"""Rebuild configs/parts/conveyor.stl: a belt conveyor drawn from trimesh's primitives, in mm as CAD exports.

The part runs along its x axis, with its belt's top at z = 0: two side rails, the belt, two end drums, a drive
motor and four legs. Each piece is a closed solid and they overlap, so the whole is watertight (every edge has
two triangles) and its inside is where any piece is (the winding number the distances take their sign from).
The drums and the motor are tessellated as finely as a CAD export is (some 10,000 triangles in all).
It is generated here, by this script, and is the repository's own (same licence as the code).
Run it from the repository root:
    .venv/bin/python configs/make_conveyor.py
"""
from pathlib import Path

import numpy as np
import trimesh

LENGTH, WIDTH, LEG_HEIGHT = 700.0, 160.0, 400.0   # [mm]
DRUM_SECTIONS = 1024


def _box(size, centre):
    return trimesh.creation.box(extents=size, transform=trimesh.transformations.translation_matrix(centre))


def _cylinder_along_y(radius, length, centre, sections):
    rotate = trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0])
    move = trimesh.transformations.translation_matrix(centre)
    return trimesh.creation.cylinder(radius=radius, height=length, sections=sections, transform=move @ rotate)


def conveyor() -> trimesh.Trimesh:
    half = LENGTH / 2
    parts = [
        _box((LENGTH, 20.0, 70.0), (0.0, WIDTH / 2 + 7.0, -32.0)),        # side rails
        _box((LENGTH, 20.0, 70.0), (0.0, -WIDTH / 2 - 7.0, -32.0)),
        _box((LENGTH - 60.0, WIDTH - 8.0, 12.0), (0.0, 0.0, -5.0)),    # the belt's top run
        _cylinder_along_y(31.0, WIDTH - 6.0, (half - 31.0, 0.0, -31.5), DRUM_SECTIONS),    # end drums
        _cylinder_along_y(31.0, WIDTH - 6.0, (-half + 31.0, 0.0, -31.5), DRUM_SECTIONS),
        _cylinder_along_y(42.0, 110.0, (half - 60.0, -WIDTH / 2 - 70.0, -50.0), DRUM_SECTIONS // 2),   # motor
    ]
    for x in (-half + 40.0, half - 40.0):
        for y in (-WIDTH / 2 + 5.0, WIDTH / 2 - 5.0):
            parts.append(_box((30.0, 30.0, LEG_HEIGHT), (x, y, -60.0 - LEG_HEIGHT / 2 + 2.0)))
    return trimesh.util.concatenate(parts)


def main() -> None:
    mesh = conveyor()
    if not mesh.is_watertight:
        raise SystemExit("the conveyor is not watertight")
    out = Path(__file__).parent / "parts" / "conveyor.stl"
    out.parent.mkdir(exist_ok=True)
    mesh.export(out)
    print(f"{out}: {len(mesh.faces)} triangles, bounds {mesh.bounds.tolist()} mm")


if __name__ == "__main__":
    main()
