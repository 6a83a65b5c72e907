"""Kinds and roles of keep-out shapes. Plain enums, no numba: the kernels take their values from here."""
from enum import IntEnum


class ShapeKind(IntEnum):
    SPHERE = 0
    BOX = 1
    CYLINDER = 2   # vertical
    REACH = 3      # the inside of the robot's reach sphere
    MESH = 4       # triangles from CAD (geometry.mesh): a grid's lower bound in the kernels


class Role(IntEnum):
    OBSTACLE = 0
    ROBOT = 1
    SAFETY_AREA = 2
    TOOL_ENVELOPE = 3   # an obstacle or safety area grown by the tool's envelope: the search's stand-in for the gripper
