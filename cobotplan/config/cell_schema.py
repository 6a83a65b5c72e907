"""The cell config: robot, keep-outs, points, sequences of moves and optimiser settings.

Every length is in metres, every time in seconds. Unknown keys are refused.
"""
import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field

from cobotplan.config.arm_schema import ArmConfig
from cobotplan.config.items_schema import ItemConfig
from cobotplan.config.safety_schema import CollaborationConfig
from cobotplan.config.sim_schema import SimulationConfig
from cobotplan.config.limits_schema import LimitsConfig, LimitsOverride
from cobotplan.config.types import MAX_COORDINATE_M, Count, Name, Number

# Strict numbers (true is not 1.0, "1" is not 1) within what a robot cell can span.
Finite = Annotated[Number, Field(ge=-MAX_COORDINATE_M, le=MAX_COORDINATE_M)]
Positive = Annotated[Number, Field(gt=0, le=MAX_COORDINATE_M)]
NonNegative = Annotated[Number, Field(ge=0, le=MAX_COORDINATE_M)]
Point3 = tuple[Finite, Finite, Finite]
Angle = Annotated[Number, Field(ge=-4 * math.pi, le=4 * math.pi)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _ShapeConfig(_Strict):
    """What every shape has: a name and the clearance kept from its surface."""

    name: Name = Field(description="named in reports and failures")
    margin: NonNegative = Field(0.02, description="clearance the tool keeps from the surface [m]")
    collaboration: CollaborationConfig | None = Field(
        None, description="safety areas only: the ISO/TS 15066 speed rule near the area (docs/safety.md)")


class SphereConfig(_ShapeConfig):
    shape: Literal["sphere"]
    center: Point3 = Field(description="centre [m]")
    radius: Positive = Field(description="[m]")


class BoxConfig(_ShapeConfig):
    shape: Literal["box"]
    min: Point3 = Field(description="lowest corner [m]")
    max: Point3 = Field(description="highest corner [m]")


class CylinderConfig(_ShapeConfig):
    shape: Literal["cylinder"]
    center: tuple[Finite, Finite] = Field(description="axis position x, y [m] (the axis is vertical)")
    radius: Positive = Field(description="[m]")
    z_min: Finite = Field(description="bottom [m]")
    z_max: Finite = Field(description="top [m]")


class MeshPoseConfig(_Strict):
    xyz: Point3 = Field((0.0, 0.0, 0.0), description="where the mesh's origin goes [m]")
    rpy: tuple[Angle, Angle, Angle] = Field((0.0, 0.0, 0.0), description="roll, pitch, yaw about xyz [rad]")


class MeshConfig(_ShapeConfig):
    """A part drawn in CAD (docs/meshes.md): its triangles, scaled to metres, then posed in the cell."""

    shape: Literal["mesh"]
    file: str = Field(description="an STL, OBJ or PLY file, relative to the cell's folder and inside it")
    unit: Literal["m", "mm"] = Field("m", description="the file's length unit (CAD exports mm)")
    scale: Positive = Field(1.0, description="a factor applied after the unit, before the pose")
    pose: MeshPoseConfig = Field(default_factory=MeshPoseConfig, description="applied after unit and scale")
    closed: bool = Field(True, description="true: a watertight solid, refused if it has open edges; false: a "
                                           "thin surface whose margin is the keep-out")
    grid_m: Annotated[Number, Field(ge=0.001, le=1.0)] | None = Field(
        None, description="the search's distance grid spacing [m]; default the finest within the grid budget")


ShapeConfig = Annotated[Union[SphereConfig, BoxConfig, CylinderConfig, MeshConfig], Field(discriminator="shape")]


class RobotConfig(_Strict):
    base: Point3 = Field((0.0, 0.0, 0.0), description="mounting position [m]")
    min_distance: Positive = Field(0.3, description="the tool stays at least this far from the base [m]")
    max_reach: Positive = Field(1.0, description="the tool stays within this distance of the base [m]")
    arm: ArmConfig | None = Field(None, description="a URDF arm that must follow every trajectory in joint space")


class BoundsConfig(_Strict):
    """Search bounds of the control points (Table 1) [m]."""

    x: tuple[Finite, Finite] = Field((-1.0, 1.0), description="lowest, highest [m]")
    y: tuple[Finite, Finite] = Field((-1.0, 1.0), description="lowest, highest [m]")
    z: tuple[Finite, Finite] = Field((0.0, 1.0), description="lowest, highest [m]")


class MoveConfig(_Strict):
    start: Name = Field(description="name of a point")
    end: Name = Field(description="name of a point")
    name: Name | None = Field(None, description="default: <sequence><k>-<k+1>")
    waypoints: list[Point3 | Name] = Field(default_factory=list,
                                          description="manual route: points [m] or point names, in order")
    limits: LimitsOverride | None = Field(None, description="this move's own limits, over the cell's")
    carries: Name | None = Field(None, description="the item carried (a name of `items` or a built-in one); "
                                                   "default the sequence's")


class SequenceConfig(_Strict):
    name: Name = Field(description="the moves' names start with it")
    safety_area: Name | None = Field(None, description="the coworker safety area active in this sequence")
    carries: Name | None = Field(None, description="the item every move of it carries (a name of `items` or a "
                                                   "built-in one); default nothing")
    moves: list[MoveConfig] = Field(min_length=1)


class SplineConfig(_Strict):
    control_points: Annotated[Count, Field(ge=3, le=64)] | Literal["auto"] = Field(
        "auto", description="including start and end (at least one is free); auto: 8, escalated to 12, 16 and "
                            "24 while the result is infeasible or more than 2 % above the route estimate")
    order: Count = Field(4, ge=2, le=8, description="B-spline order (4 = cubic)")


class OptimizerConfig(_Strict):
    """Artificial Bee Colony (Table 1) followed by Nelder-Mead."""

    colony_size: Count = Field(32, ge=4, le=4096, description="NP; food sources FN = NP / 2")
    iterations: Count = Field(10_000, ge=1, le=10_000_000, description="ABC cycles")
    modification_rate: Number = Field(0.8, gt=0, le=1, description="MR")
    limit: Count | None = Field(None, ge=1, le=10**9, description="trials before a source is abandoned; default FN * D")
    scout_period: Count | None = Field(None, ge=1, le=10**9, description="SPP [cycles]; default FN * D")
    seed: Count = Field(1, ge=0, le=2**63 - 1, description="root seed; every move gets its own stream")
    restarts: Count = Field(1, ge=1, le=64, description="independent ABC runs per move; the best is kept")
    nelder_mead_evaluations: Count = Field(4000, ge=0, le=10**8, description="budget of the final simplex refinement")
    stall_iterations: Count | None = Field(2000, ge=1, le=10_000_000,
                                           description="stop a search whose feasible best has not improved by 1e-4 "
                                                       "(relative) for this many cycles; null: run every cycle")


class RRTConfig(_Strict):
    """The RRT* baseline of `compare --rrt` (OMPL)."""

    iterations: Count = Field(20_000, ge=1, le=10_000_000, description="RRT* iterations per move")
    range_m: Number = Field(0.05, gt=0, le=10, description="longest tree edge [m]")
    goal_bias: Number = Field(0.05, ge=0, le=1, description="probability of sampling the goal")
    resolution_m: Positive | None = Field(None, description="motion check step [m]; default: a quarter of the "
                                                            "smallest positive margin (at most 2.5 mm)")
    seed: Count | None = Field(None, ge=0, le=2**63 - 1, description="root seed; default the optimiser's")


class CellConfig(_Strict):
    """One robot cell: its limits, robot, keep-outs, points and the sequences of moves of its cycle."""

    name: Name = Field(description="the results go to results/NAME/")
    limits: LimitsConfig = Field(default_factory=LimitsConfig, description="the tool's limits for every move")
    robot: RobotConfig = Field(default_factory=RobotConfig, description="the robot's base, reach and arm")
    bounds: BoundsConfig = Field(default_factory=BoundsConfig, description="where the control points may go")
    obstacles: list[ShapeConfig] = Field(default_factory=list, description="fixtures the tool and links keep out of")
    safety_areas: list[ShapeConfig] = Field(default_factory=list,
                                            description="the coworker's areas, kept out of while a sequence names one")
    points: dict[Name, Point3] = Field(description="named points [m]")
    items: dict[Name, ItemConfig] = Field(default_factory=dict, description="payloads the moves carry, by name")
    sequences: list[SequenceConfig] = Field(min_length=1, description="the cycle: sequences of moves, in order")
    spline: SplineConfig = Field(default_factory=SplineConfig, description="the path's B-spline")
    optimizer: OptimizerConfig = Field(default_factory=OptimizerConfig, description="the search's budget and seed")
    check_points: Count = Field(50, ge=2, le=10_000, description="collision check points along a candidate path")
    rrt: RRTConfig = Field(default_factory=RRTConfig, description="the RRT* baseline of compare --rrt")
    simulation: SimulationConfig = Field(default_factory=SimulationConfig,
                                         description="the physics and servo of cobotplan simulate")
