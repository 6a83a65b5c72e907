"""The checked cell: plain data the core receives (built from a validated CellConfig)."""
import hashlib
import json
from dataclasses import dataclass, field as _field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.config.cell_schema import BoxConfig, CellConfig, CylinderConfig, MeshConfig, SphereConfig
from cobotplan.config.loading import load_yaml, validate
from cobotplan.config.types import MAX_COORDINATE_M, check_name
from cobotplan.errors import InputError
from cobotplan.geometry.shapes import KeepOuts, MeshSolid, Role, Shape, ShapeKind
from cobotplan.payload.items import Item, carried, cell_items
from cobotplan.profile.limits import MAX_SETPOINTS, Limits

if TYPE_CHECKING:
    from cobotplan.arm.model import Arm

# Shorter than this is not a move of the cell but a typo or a duplicated point.
MIN_MOVE_M = 1e-3


@dataclass(frozen=True)
class Move:
    name: str
    sequence: str
    start: np.ndarray
    end: np.ndarray
    waypoints: np.ndarray      # (k, 3) manual route between start and end
    limits: Limits
    keepouts: KeepOuts
    safety_area: str | None
    arm: "Arm | None" = None   # the arm that must follow the move in joint space
    item: Item | None = None   # what the tool carries (None: nothing)

    @property
    def route(self) -> np.ndarray:
        """start, waypoints, end."""
        return np.vstack([self.start, self.waypoints.reshape(-1, 3), self.end])


@dataclass(frozen=True)
class Cell:
    config: CellConfig
    moves: tuple[Move, ...]
    obstacles: tuple[Shape, ...]
    safety_areas: tuple[Shape, ...]
    robot: tuple[Shape, ...]
    file: Path | None = None   # the YAML it was loaded from (absolute), recorded in summary.json
    arm: "Arm | None" = None
    # what the tool keeps out of with every safety area active (the obstacles and areas grown by the tool's
    # envelope with an arm, the robot's own shapes): a path of no sequence, such as `profile --arm`'s
    tool_keepouts: KeepOuts = KeepOuts(())
    items: dict = _field(default_factory=dict)   # name -> Item (None: nothing), the built-in ones too

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def bounds(self) -> np.ndarray:
        b = self.config.bounds
        return np.array([b.x, b.y, b.z], dtype=float)

    def all_shapes(self) -> tuple[Shape, ...]:
        return self.obstacles + self.safety_areas + self.robot[:1]

    def fingerprint(self) -> str:
        """Hash of everything that decides the optimised results (for caches and `compare`);
        the RRT* baseline's and the simulation's settings do not, and are left out."""
        content = self.config.model_dump(mode="json", exclude={"rrt", "simulation"})
        if self.arm is not None:   # the URDF's content, not its path, decides
            content["arm_urdf_sha256"] = self.arm.urdf_sha256
            if self.arm.self_pairs is not None:   # the SRDF's content (or the derivation) decides which pairs count
                content["arm_self_pairs"] = self.arm.self_pairs.digest
        text = json.dumps(content, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _rule(cfg, role: Role, field: str):
    """A safety area's collaboration rule (None: none); refused on any other shape."""
    c = cfg.collaboration
    if c is None:
        return None
    if role is not Role.SAFETY_AREA:
        raise InputError(f"{field}.collaboration", c.mode, "applies to safety areas only")
    from cobotplan.safety.iso15066 import CollaborationRule, Mode, Separation, body_region

    if c.mode == "pfl":
        return CollaborationRule(Mode.PFL, float(c.zone_m), region=body_region(c.body_region, f"{field}.collaboration.body_region"))
    return CollaborationRule(Mode.SSM, float(c.zone_m), separation=Separation(
        float(c.human_speed_m_s), float(c.reaction_time_s), float(c.stopping_time_s), float(c.intrusion_m),
        float(c.uncertainty_m)))


def _shape(cfg, role: Role, field: str, cell_dir: Path | None = None) -> Shape:
    return replace(_bare_shape(cfg, role, field, cell_dir), collaboration=_rule(cfg, role, field))


def _bare_shape(cfg, role: Role, field: str, cell_dir: Path | None = None) -> Shape:
    if isinstance(cfg, MeshConfig):
        from cobotplan.geometry.mesh import load_mesh
        from cobotplan.geometry.mesh_grid import distance_grid

        mesh = load_mesh(cfg, cell_dir, field, MAX_COORDINATE_M)
        grid = distance_grid(mesh, cfg, field)
        solid = MeshSolid(mesh, grid)
        return Shape(cfg.name, ShapeKind.MESH, solid.row(), cfg.margin, role, solid=solid)
    if isinstance(cfg, SphereConfig):
        return Shape(cfg.name, ShapeKind.SPHERE, (*cfg.center, cfg.radius), cfg.margin, role)
    if isinstance(cfg, BoxConfig):
        lo, hi = np.array(cfg.min), np.array(cfg.max)
        if np.any(hi <= lo):
            raise InputError(f"{field}.max", list(cfg.max), f"must exceed min {list(cfg.min)} on every axis")
        return Shape(cfg.name, ShapeKind.BOX, (*cfg.min, *cfg.max), cfg.margin, role)
    if isinstance(cfg, CylinderConfig):
        if cfg.z_max <= cfg.z_min:
            raise InputError(f"{field}.z_max", cfg.z_max, f"must exceed z_min {cfg.z_min}")
        return Shape(cfg.name, ShapeKind.CYLINDER, (*cfg.center, cfg.radius, cfg.z_min, cfg.z_max), cfg.margin, role)
    raise TypeError(cfg)


def _arm_shapes(arm, bounds: np.ndarray) -> tuple[Shape, ...]:
    """The tool-point shell the arm reaches with the tool pointing down, and the base's vertical axis
    (see arm.reach)."""
    from cobotplan.arm.reach import AXIS_KEEPOUT_M, reach_shell

    shell = reach_shell(arm)
    base = arm.placements[0][:3, 3]
    return (Shape("arm keep-out", ShapeKind.SPHERE, (*shell.centre, shell.inner_m), 0.0, Role.ROBOT),
            Shape("arm reach", ShapeKind.REACH, (*shell.centre, shell.outer_m), 0.0, Role.ROBOT),
            Shape("arm axis keep-out", ShapeKind.CYLINDER, (base[0], base[1], AXIS_KEEPOUT_M, bounds[2, 0] - 1.0,
                                                             bounds[2, 1] + 1.0), 0.0, Role.ROBOT))


def _with_envelopes(areas: tuple[Shape, ...], envelope) -> tuple[Shape, ...]:
    """Safety areas, and with an arm (an envelope) each also grown by the tool's envelope."""
    return areas if envelope is None else areas + tuple(_enveloped(a, envelope) for a in areas)


def with_item(envelope, item: Item | None):
    """The tool's envelope grown to hold the item it carries where it has a shape (its `size_m` box, placed at
    its centre of mass in the tool frame, at any yaw): the search keeps the item clear as it does the gripper.
    An item without one (a liquid's container is given by its inside only) is not kept clear."""
    from cobotplan.arm.reach import ToolEnvelope

    if item is None or item.size_m is None:
        return envelope
    c, half = np.asarray(item.com_m, float), np.asarray(item.size_m, float) / 2
    corners = np.array([[sx, sy] for sx in (-1, 1) for sy in (-1, 1)]) * half[:2] + c[:2]
    radius = float(np.max(np.hypot(corners[:, 0], corners[:, 1])))
    return ToolEnvelope(max(envelope.radius_m, radius), max(envelope.below_m, float(c[2] + half[2])),
                        max(envelope.above_m, float(half[2] - c[2])))


def _enveloped(shape: Shape, envelope) -> Shape:
    """The shape grown by the tool's envelope (a vertical cylinder around the tool point): the tool point
    clear of it keeps the gripper clear of the shape (a box or cylinder grown sideways by the radius, down by
    the height above the tool point, up by the depth below it; a sphere taken as its bounding cylinder)."""
    r, lo, hi = envelope.radius_m, envelope.above_m, envelope.below_m
    name = f"{shape.name} (tool envelope)"
    if shape.kind == ShapeKind.MESH:   # the same grid, read on balls that cover the envelope's cylinder
        from cobotplan.geometry.mesh_grid import Growth

        solid = replace(shape.solid, growth=Growth.of_cylinder(r, hi, lo))
        return Shape(name, ShapeKind.MESH, solid.row(), shape.margin, Role.TOOL_ENVELOPE,
                     solid=solid)
    if shape.kind == ShapeKind.BOX:
        x0, y0, z0, x1, y1, z1 = shape.params
        return Shape(name, ShapeKind.BOX, (x0 - r, y0 - r, z0 - lo, x1 + r, y1 + r, z1 + hi), shape.margin,
                     Role.TOOL_ENVELOPE)
    if shape.kind == ShapeKind.CYLINDER:
        cx, cy, radius, z0, z1 = shape.params
        return Shape(name, ShapeKind.CYLINDER, (cx, cy, radius + r, z0 - lo, z1 + hi), shape.margin, Role.TOOL_ENVELOPE)
    cx, cy, cz, radius = shape.params
    return Shape(name, ShapeKind.CYLINDER, (cx, cy, radius + r, cz - radius - lo, cz + radius + hi), shape.margin,
                 Role.TOOL_ENVELOPE)


def build_cell(cfg: CellConfig, source: str = "cell", cell_dir: Path | None = None) -> Cell:
    if cfg.spline.control_points != "auto" and cfg.spline.control_points < cfg.spline.order:
        raise InputError(f"{source}: spline.control_points", cfg.spline.control_points,
                         f"must be >= spline.order ({cfg.spline.order})")
    for axis in ("x", "y", "z"):
        lo, hi = getattr(cfg.bounds, axis)
        if hi <= lo:
            raise InputError(f"{source}: bounds.{axis}", [lo, hi], "upper bound must exceed lower bound")
    names: set[str] = set()
    obstacles, areas = [], {}
    for i, o in enumerate(cfg.obstacles):
        obstacles.append(_shape(o, Role.OBSTACLE, f"{source}: obstacles.{i}", cell_dir))
    for i, a in enumerate(cfg.safety_areas):
        areas[a.name] = _shape(a, Role.SAFETY_AREA, f"{source}: safety_areas.{i}", cell_dir)
    for i, s in enumerate(obstacles + list(areas.values())):
        if s.name in names:
            raise InputError(f"{source}: name", s.name, "shape names must be unique")
        names.add(s.name)
    r = cfg.robot
    if r.max_reach <= r.min_distance:
        raise InputError(f"{source}: robot.max_reach", r.max_reach, f"must exceed robot.min_distance {r.min_distance}")
    robot = (Shape("robot keep-out", ShapeKind.SPHERE, (*r.base, r.min_distance), 0.0, Role.ROBOT),
             Shape("robot reach", ShapeKind.REACH, (*r.base, r.max_reach), 0.0, Role.ROBOT))
    bounds = np.array([cfg.bounds.x, cfg.bounds.y, cfg.bounds.z])
    arm, envelope = None, None
    if r.arm is not None:
        from cobotplan.arm.model import cached_arm

        from cobotplan.arm.reach import tool_envelope

        arm = cached_arm(r.arm, cell_dir, f"{source}: robot.arm")
        robot = robot + _arm_shapes(arm, bounds)
        envelope = tool_envelope(arm)
    if arm is None:
        for i, a in enumerate(cfg.safety_areas):
            if a.collaboration is not None:   # the zones' caps slow a move where its arm is followed
                raise InputError(f"{source}: safety_areas.{i}.collaboration", a.collaboration.mode,
                                 "needs robot.arm: the speed caps act where the arm follows a move, and PFL's "
                                 "effective mass is the arm's")
    grown = tuple(_enveloped(o, envelope) for o in obstacles) if arm is not None else ()
    shared = cfg.limits.to_limits()
    items = cell_items(cfg.items, f"{source}: items")
    moves, seen, out_of_reach = [], set(), {}
    for si, seq in enumerate(cfg.sequences):
        if seq.safety_area is not None and seq.safety_area not in areas:
            raise InputError(f"{source}: sequences.{si}.safety_area", seq.safety_area, "no safety area of that name")
        active = _with_envelopes((areas[seq.safety_area],) if seq.safety_area else (), envelope)
        keep = KeepOuts(tuple(obstacles) + grown + robot + active)
        sequence_item = carried(items, seq.carries, f"{source}: sequences.{si}.carries")
        area = (areas[seq.safety_area],) if seq.safety_area else ()
        for mi, m in enumerate(seq.moves):
            field = f"{source}: sequences.{si}.moves.{mi}"
            name = m.name or f"{seq.name}{mi + 1}-{mi + 2}"
            try:
                check_name(name)
            except ValueError as exc:
                raise InputError(f"{field}.name", name, f"{exc} (set the move's name)") from None
            if name in seen:
                raise InputError(f"{field}.name", name, "move names must be unique")
            seen.add(name)
            start, end = _point(cfg, m.start, f"{field}.start"), _point(cfg, m.end, f"{field}.end")
            if np.linalg.norm(end - start) < MIN_MOVE_M:
                raise InputError(f"{field}.end", m.end, f"is {np.linalg.norm(end - start):.3g} m from the start "
                                                        f"point {m.start}: a move spans at least {MIN_MOVE_M:g} m")
            wps = np.array([_point(cfg, w, f"{field}.waypoints.{k}") for k, w in enumerate(m.waypoints)]).reshape(-1, 3)
            labelled = [(f"{field}.start", m.start, start), (f"{field}.end", m.end, end)]
            labelled += [(f"{field}.waypoints.{k}", w, p) for k, (w, p) in enumerate(zip(m.waypoints, wps))]
            for f, label, p in labelled:
                _check_bounds(f, label, p, bounds)
            if arm is not None:
                _record_out_of_reach(arm, name, labelled, np.vstack([start, wps, end]), field, out_of_reach)
            item = sequence_item if m.carries is None else carried(items, m.carries, f"{field}.carries")
            # an item with a shape grows the tool's envelope: it is kept clear as the gripper is
            held = with_item(envelope, item) if envelope is not None else None
            move_keep = keep if held == envelope else \
                KeepOuts(tuple(obstacles) + tuple(_enveloped(o, held) for o in obstacles) + robot +
                         _with_envelopes(area, held))
            if not out_of_reach:
                for f, label, p in labelled:
                    _check_point(f, label, p, move_keep, bounds)
            limits = shared.replace(**m.limits.model_dump()) if m.limits else shared
            _check_setpoint_count(field, np.vstack([start, wps, end]), limits)
            if arm is not None:
                _check_joint_time(arm, r.arm, f"{source}: robot.arm", float(np.linalg.norm(end - start)), limits)
            limits = _slosh_capped(limits, item, arm, field if m.carries is not None else f"{source}: sequences.{si}")
            moves.append(Move(name, seq.name, start, end, wps, limits, move_keep, seq.safety_area, arm, item))
    if out_of_reach:   # every point and route the arm cannot reach, in one line
        first_field = next(iter(out_of_reach.values()))[0]
        listed = ", ".join(f"{what} by {short:.3g} m" for what, (_, short) in out_of_reach.items())
        raise InputError(first_field, list(out_of_reach)[0], f"out of the arm's reach with the tool pointing down: "
                                                             f"{listed}")
    tool_keepouts = KeepOuts(tuple(obstacles) + grown + robot + _with_envelopes(tuple(areas.values()), envelope))
    return Cell(cfg, tuple(moves), tuple(obstacles), tuple(areas.values()), robot, arm=arm,
                tool_keepouts=tool_keepouts, items=items)


def _slosh_capped(limits: Limits, item: Item | None, arm, field: str) -> Limits:
    """A move carrying a liquid with a max_slosh_deg: its acceleration limit no higher than the steady
    acceleration that tilts the surface so far, so that the search counts it; the swing on top is checked with
    the arm's checks, which slow the move where it binds (planning.arm.retime). Without an arm nothing
    follows the move to check it: refused."""
    liquid = item.liquid if item is not None else None
    if liquid is None or liquid.max_slosh_deg is None:
        return limits
    if arm is None:
        raise InputError(f"{field}.carries", item.name, "a liquid with max_slosh_deg needs robot.arm: its slosh is "
                                                        "checked, and slowed for, where the arm follows the move")
    from cobotplan.payload.slosh import acceleration_for_tilt

    return limits.replace(a_max=min(limits.a_max, acceleration_for_tilt(liquid.max_slosh_deg)))


def _record_out_of_reach(arm, move: str, labelled, route: np.ndarray, field: str, out_of_reach: dict) -> None:
    """Record the move's points (each point once over the cell) and its manual route if the arm cannot reach
    them with the tool pointing down, and by how much; the route only when its own points are reachable."""
    from cobotplan.arm.reach import ik_reach, route_reach

    names = [label if isinstance(label, str) else f"{move} waypoint {f.rsplit('.', 1)[-1]}" for f, label, _ in labelled]
    for name, (f, _, p) in zip(names, labelled):
        if name not in out_of_reach:
            short = ik_reach(arm, p)
            if short > 0:
                out_of_reach[name] = (f, short)
    if route.shape[0] > 2 and not any(name in out_of_reach for name in names):
        short = route_reach(arm, route)
        if short > 0:
            out_of_reach[f"the manual route of {move}"] = (f"{field}.waypoints", short)


def _check_setpoint_count(field: str, route: np.ndarray, limits: Limits) -> None:
    """A move whose manual route at full speed already needs more setpoints than a trajectory may hold
    is bad input (the limits are off by orders of magnitude), refused before any work."""
    seconds = float(np.sum(np.linalg.norm(np.diff(route, axis=0), axis=1))) / limits.v_max
    if seconds / limits.dt > MAX_SETPOINTS:
        raise InputError(f"{field}.limits", f"v_max={limits.v_max:g} dt={limits.dt:g}",
                         f"the route takes {seconds:.3g} s at v_max: more than {MAX_SETPOINTS:.0e} setpoints")


def _check_joint_time(arm, cfg, field: str, distance_m: float, limits: Limits) -> None:
    """Joint limits so low that no motion of the move fits in a trajectory's setpoints are bad input,
    refused before any work (a joint acceleration limit of 1e-300 ran for a minute before failing)."""
    from cobotplan.arm.reach import joint_time_floor

    floor = joint_time_floor(arm, distance_m)
    if floor.seconds / limits.dt <= MAX_SETPOINTS:
        return
    if floor.bound == "speed":
        name, value = "joint_speed_scale", cfg.joint_speed_scale
    elif cfg.joint_acceleration_limit is not None:
        name, value = "joint_acceleration_limit", cfg.joint_acceleration_limit
    else:
        name, value = "joint_acceleration_scale", cfg.joint_acceleration_scale
    raise InputError(f"{field}.{name}", value, f"the joints need at least {floor.seconds:.3g} s to move the tool "
                                               f"{distance_m:.3g} m: more than {MAX_SETPOINTS:.0e} setpoints")


def _point(cfg: CellConfig, ref, field: str) -> np.ndarray:
    if isinstance(ref, str):
        if ref not in cfg.points:
            raise InputError(field, ref, "unknown point")
        return np.array(cfg.points[ref], dtype=float)
    return np.array(ref, dtype=float)


def _check_bounds(field: str, label, p: np.ndarray, bounds: np.ndarray) -> None:
    out = (p < bounds[:, 0] - 1e-12) | (p > bounds[:, 1] + 1e-12)
    if out.any():
        axis = "xyz"[int(np.argmax(out))]
        raise InputError(field, label if isinstance(label, str) else p.tolist(),
                         f"{axis} = {p[int(np.argmax(out))]:.4g} m is outside the search bounds")


def _check_point(field: str, label, p: np.ndarray, keep: KeepOuts, bounds: np.ndarray) -> None:
    _check_bounds(field, label, p, bounds)
    for shape, d in zip(keep.shapes, keep.min_distances(p[None, :])):
        if d < shape.margin - 1e-12:
            what = {"robot reach": "out of the robot's reach",
                    "robot keep-out": "inside the robot's keep-out",
                    "arm reach": "outside the shell the search keeps the tool in (the arm's reach, tool down)",
                    "arm keep-out": "inside the arm's inner keep-out (tool down, too close to its base)",
                    "arm axis keep-out": "too close to the arm base's vertical axis (joint 1 would spin)"}.get(shape.name, f"inside {shape.role.name.lower().replace('_', ' ')} '{shape.name}' (with its margin)")
            raise InputError(field, label if isinstance(label, str) else p.tolist(),
                             f"{what}: clearance {d:.4g} m < {shape.margin:.4g} m")


def load_cell(path: Path) -> Cell:
    cfg = validate(CellConfig, load_yaml(path), str(path))
    return replace(build_cell(cfg, str(path), Path(path).resolve().parent), file=Path(path).resolve())
