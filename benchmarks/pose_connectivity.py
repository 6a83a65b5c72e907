"""Whether the arm's clear poses along a move's straight line join up: the clear IK poses (IK from home and
the scattered starts, links out of every margin) at evenly spread points, and the first point where none
is within a step of a pose reached at the point before. A break means that no start pose, pose along the
route or slowing carries the arm along this line: the tool's path itself must change.

    python benchmarks/pose_connectivity.py CELL.yaml MOVE [POINTS]     (default 41 points)
"""
import sys
from pathlib import Path

import numpy as np

STEPS_RAD = (0.2, 0.4, 0.8)   # the largest joint change allowed between poses at neighbouring points


def main(cell_file: Path, move_name: str, points: int = 41) -> None:
    from cobotplan.arm.poses import clear_poses, pose_jump
    from cobotplan.model.cell import load_cell

    cell = load_cell(cell_file)
    move = next(m for m in cell.moves if m.name == move_name)
    fractions = np.linspace(0.0, 1.0, points)
    layers = [clear_poses(move.arm, move.start + f * (move.end - move.start), move.keepouts.shapes) for f in fractions]
    print(f"{move_name}: clear poses at {points} points of its line: {[len(layer) for layer in layers]}")
    for step in STEPS_RAD:
        reached = list(layers[0])
        for k in range(1, points):
            reached = [p for p in layers[k] if any(pose_jump(move.arm, r.joints, p.joints).rad < step for r in reached)]
            if not reached:
                print(f"  steps under {step} rad: no pose carries on at {100 * fractions[k]:.1f} % of the line")
                break
        else:
            print(f"  steps under {step} rad: {len(reached)} poses reach the end")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2], *(int(a) for a in sys.argv[3:4]))
