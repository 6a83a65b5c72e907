"""The MuJoCo model of a cell's arm, built in code from the arm's own data, never downloaded.

The arm's data is what the URDF gives (arm.model): each joint's frame and axis, the body it moves (the URDF's
inertials, the fixed links merged by pinocchio) and its links' collision hulls (MuJoCo collides convex hulls, as
the planner's link check does). On top: the drives' rotor inertia (armature), viscous and dry friction, the item
fixed to the tool point (its open liquid as the slosh model's pendulum, hinged at the item's centre of mass),
and the cell's obstacles and the move's safety area as static shapes. Links and item collide with those shapes
only (self-collision is not modelled); any contact is reported.
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cobotplan.geometry.kinds import Role, ShapeKind
from cobotplan.payload.items import GRAVITY_M_S2

if TYPE_CHECKING:
    from cobotplan.arm.model import Arm
    from cobotplan.geometry.shapes import Shape
    from cobotplan.payload.items import Item

# what the simulation puts in the scene: the physical shapes (the robot's reach shells and the tool's
# envelopes are the search's stand-ins, not things a link can touch)
PHYSICAL_ROLES = (Role.OBSTACLE, Role.SAFETY_AREA)
# a point bob's own inertia [kg m^2 per kg]: MuJoCo needs one; negligible beside m L^2
BOB_RADIUS_M = 1e-3
MOVING, STATIC = 1, 2     # contype / conaffinity bits: moving geoms touch static ones, never each other


@dataclass(frozen=True)
class Physics:
    """The plant's joint properties, one value per joint."""

    armature_kg_m2: np.ndarray
    damping_nm_s_per_rad: np.ndarray
    friction_loss_nm: np.ndarray
    timestep_s: float


@dataclass
class Scene:
    model: object                  # mujoco.MjModel
    data: object                   # mujoco.MjData
    qpos: np.ndarray               # the arm's joints' addresses in qpos
    dofs: np.ndarray               # ... in qvel
    tool_site: int
    hinge_body: int                # the slosh pendulum's hinge and bob (-1: no liquid)
    bob_body: int
    moving_geoms: dict             # geom id -> the link (or item) it belongs to
    static_geoms: dict             # geom id -> the shape's name


def _quat(rotation: np.ndarray) -> np.ndarray:
    import mujoco

    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rotation, float).ravel())
    return q


def body_inertia(parameters: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre of mass, full inertia about it as MuJoCo orders it: xx yy zz xy xz yz) from pinocchio's
    dynamic parameters (m, m c, the inertia about the frame's origin: xx xy yy xz yz zz)."""
    m = float(parameters[0])
    c = np.asarray(parameters[1:4], float) / m
    xx, xy, yy, xz, yz, zz = parameters[4:10]
    about_origin = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    about_com = about_origin - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return m, c, np.array([about_com[0, 0], about_com[1, 1], about_com[2, 2],
                           about_com[0, 1], about_com[0, 2], about_com[1, 2]])


def _shape_geom(body, shape: "Shape", mujoco) -> object:
    p = shape.params
    if shape.kind == ShapeKind.BOX:
        lo, hi = np.array(p[:3]), np.array(p[3:6])
        return body.add_geom(name=shape.name, type=mujoco.mjtGeom.mjGEOM_BOX, size=(hi - lo) / 2, pos=(hi + lo) / 2)
    if shape.kind == ShapeKind.CYLINDER:
        cx, cy, r, z0, z1 = p[:5]
        return body.add_geom(name=shape.name, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r, (z1 - z0) / 2, 0],
                             pos=[cx, cy, (z0 + z1) / 2])
    cx, cy, cz, r = p[:4]
    return body.add_geom(name=shape.name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], pos=[cx, cy, cz])


def build_scene(arm: "Arm", item: "Item | None", shapes: tuple["Shape", ...], physics: Physics) -> Scene:
    """The MuJoCo model and data of the arm carrying item among shapes (only their physical ones)."""
    import mujoco

    spec = mujoco.MjSpec()
    spec.modelname = "cobotplan"
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.option.timestep = physics.timestep_s
    spec.option.gravity = [0.0, 0.0, -GRAVITY_M_S2]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    moving, static = {}, {}
    parent = spec.worldbody
    for i, name in enumerate(arm.joint_names):
        placement = arm.placements[i]
        body = parent.add_body(name=f"{name}_body", pos=placement[:3, 3], quat=_quat(placement[:3, :3]))
        mass, com, inertia = body_inertia(arm.inertias[i])
        body.mass, body.ipos, body.fullinertia = mass, com, inertia
        body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=arm.axes[i],
                       armature=float(physics.armature_kg_m2[i]), damping=float(physics.damping_nm_s_per_rad[i]),
                       frictionloss=float(physics.friction_loss_nm[i]))
        for k, link in enumerate(arm.links):
            if link.joint != i:
                continue
            mesh = spec.add_mesh(name=f"hull{k}", uservert=np.ascontiguousarray(link.vertices, float).ravel())
            geom = body.add_geom(name=f"{link.name}#{k}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh.name,
                                 pos=link.placement[:3, 3], quat=_quat(link.placement[:3, :3]),
                                 contype=MOVING, conaffinity=0, mass=0.0)
            moving[geom.name] = link.name
        parent = body
    tool = parent.add_site(name="tool", pos=arm.tool[:3, 3], quat=_quat(arm.tool[:3, :3]))
    hinge_name = bob_name = None
    if item is not None and item.mass_kg > 0:
        hinge_name, bob_name = _add_item(spec, parent, arm, item, moving, mujoco)
    world = spec.worldbody
    for shape in shapes:
        # MuJoCo collides a mesh as its convex hull, which would fill a conveyor's or a fixture's hollows: a
        # mesh is not in the simulation's contacts; the plan's links are checked against its triangles (coal)
        if shape.role in PHYSICAL_ROLES and shape.solid is None:
            geom = _shape_geom(world, shape, mujoco)
            geom.contype, geom.conaffinity = 0, MOVING
            static[geom.name] = shape.name
    model = spec.compile()
    data = mujoco.MjData(model)
    joints = [model.joint(name) for name in arm.joint_names]
    return Scene(model, data, np.array([j.qposadr[0] for j in joints]), np.array([j.dofadr[0] for j in joints]),
                 model.site(tool.name).id,
                 model.body(hinge_name).id if hinge_name else -1, model.body(bob_name).id if bob_name else -1,
                 {model.geom(g).id: link for g, link in moving.items()},
                 {model.geom(g).id: name for g, name in static.items()})


def _add_item(spec, last, arm: "Arm", item: "Item", moving: dict, mujoco) -> tuple[str | None, str | None]:
    """The item's body at the tool point; its liquid's sloshing share as a pendulum hinged at its centre of
    mass (slosh model: payload.slosh). Returns the pendulum's hinge and bob bodies' names (None: no liquid)."""
    from cobotplan.payload.slosh import slosh_mode

    holder = last.add_body(name="item", pos=arm.tool[:3, 3], quat=_quat(arm.tool[:3, :3]))
    com = np.asarray(item.com_m, float)
    mode = slosh_mode(item.liquid) if item.liquid is not None else None
    sloshing = item.mass_kg * mode.mass_fraction if mode is not None else 0.0
    rigid = item.mass_kg - sloshing
    holder.mass, holder.ipos = max(rigid, 1e-9), com
    holder.inertia = np.maximum(np.asarray(item.inertia_kg_m2, float) * (rigid / item.mass_kg), 1e-12)
    size = _item_size(item)
    if size is not None:
        geom = holder.add_geom(name="item", type=size[0], size=size[1], pos=com, contype=MOVING, conaffinity=0,
                               mass=0.0)
        moving[geom.name] = f"item {item.name}"
    if mode is None:
        return None, None
    # the pendulum hangs down: the tool's z axis points down in every move, so the bob is at +L on it
    hinge = holder.add_body(name="slosh_hinge", pos=com)
    hinge.add_joint(name="slosh", type=mujoco.mjtJoint.mjJNT_BALL,
                    damping=2 * mode.damping_ratio * mode.frequency_rad_s * sloshing * mode.length_m**2)
    hinge.mass, hinge.ipos = sloshing, [0.0, 0.0, mode.length_m]
    hinge.inertia = [sloshing * BOB_RADIUS_M**2] * 3
    bob = hinge.add_body(name="slosh_bob", pos=[0.0, 0.0, mode.length_m])
    bob.mass, bob.inertia = 1e-9, [1e-15] * 3
    return hinge.name, bob.name


def _item_size(item: "Item"):
    """The item's contact shape (MuJoCo geom type, size): its `size_m` box, else none (model.cell.with_item: the
    planner keeps that box clear, and nothing else of the item)."""
    import mujoco

    if item.size_m is not None:
        return mujoco.mjtGeom.mjGEOM_BOX, np.asarray(item.size_m, float) / 2
    return None


def slosh_tilt_deg(scene: Scene) -> float:
    """The pendulum rod's angle from the world's vertical [deg] (0 without a liquid)."""
    if scene.hinge_body < 0:
        return 0.0
    rod = scene.data.xpos[scene.bob_body] - scene.data.xpos[scene.hinge_body]
    return float(np.degrees(np.arccos(np.clip(-rod[2] / np.linalg.norm(rod), -1.0, 1.0))))
