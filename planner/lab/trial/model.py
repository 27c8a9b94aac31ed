"""The MuJoCo model of a trial: the scaled Talos among a scenario's solids.

How the URDF becomes a MuJoCo model (``build_model``):

- The URDF is the one pinocchio loads (``talos_reduced.urdf`` scaled by
  :mod:`robots.urdf_scale`), its ``package://`` paths resolved to the installed
  ``example-robot-data`` share folder, with ``discardvisual`` (the viewer draws
  pinocchio's visual model) and ``fusestatic="false"`` (every link stays a body). The
  root body gets a free joint: ``nq = 39``, ``nv = 38`` like pinocchio's free-flyer
  model. Collision meshes MuJoCo cannot decode (HyQ's Collada files) are added as the
  vertices pinocchio loaded, and inertias that are not positive definite (HyQ's 1e-6
  placeholders) as their diagonals. Masses and inertias are the URDF's (58.045 kg);
  added geometries carry no mass.
- **Contact geometry.** Each limb gets a thin box on the robot side of its contact
  frame: the sole rectangle (0.24 x 0.14 m) for a foot, the 3 cm hand patch for a hand,
  so that the simulated contact area is the rectangle whose corners the equilibrium
  tests use; a ball foot (HyQ's) gets a sphere of its radius on its centre. The
  collision meshes of the end effectors (``Limb.links``) do not touch the environment
  (the box stands for them); every other robot mesh does (an unplanned
  contact of a knee or an elbow is simulated, not ignored). Robot-robot collisions are
  off (the planner's postures are collision-free; contacts inside the robot would only
  slow the solver).
- **Scenario solids** (:func:`add_terrain`): one static box per box surface with its
  size, pose and friction ``mu``; one convex slab per polygon face (of the scenario or
  extracted from a mesh) and per remaining mesh triangle, since MuJoCo collides a mesh
  by its convex hull. The environment has contact ``priority`` over the robot, so a contact's
  friction is the surface's. ``condim = 3``: Coulomb friction without torsional or
  rolling terms, like the point contacts of the tests; a flat box-on-box contact gives
  MuJoCo's corner contacts, so a face carries a wrench cone as four points do.
- **Friction cone**: elliptic (the true circular Coulomb cone) with ``impratio = 10``
  and the no-slip post-solver, so static friction does not creep. The tests' pyramids
  (``m`` generators, inscribed in the circle) are inside MuJoCo's cone: whatever a test
  accepts, the simulator's cone accepts too; the simulator can only be more lenient.
- **Integration**: ``implicitfast``, 2 ms step (``TrialOptions.timestep``), joint armature 0.05 kg m^2 (the light
  wrist and finger links diverge without it). The joint PD of the controller is MuJoCo's
  joint spring-damper (``stiffness`` about ``springref`` = the planned posture, and
  ``damping``), integrated implicitly.

World frame, z up, gravity -9.81 m/s^2 along z; metres, kilograms, newtons.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from robots import Robot
from robots.assets import share_dir

from ...errors import TrialError
from .options import TrialOptions

#: thickness of the contact boxes added under soles and hands, m
CONTACT_BOX_THICKNESS = 0.01
_ROBOT = 1  # contype bit of robot geoms, conaffinity bit of the boxes


def mujoco():
    """The ``mujoco`` module, or an error saying how to install it."""
    try:
        import mujoco as mj
    except ImportError as exc:  # pragma: no cover - exercised only without the extra
        raise TrialError(
            "simulated trials need MuJoCo: pip install 'robust-equilibrium[sim]' (or pip install mujoco)"
        ) from exc
    return mj


@dataclass(frozen=True)
class SimModel:
    """A compiled MuJoCo model with the maps to and from pinocchio.

    Attributes:
        model: the ``mujoco.MjModel``.
        qpos_index: (nq - 7,) MuJoCo qpos address of each pinocchio joint coordinate q[7:].
        dof_index: (nv - 6,) MuJoCo dof address of each pinocchio velocity v[6:].
        limb_body: limb -> MuJoCo body id that carries its contact frame.
        limb_frame: limb -> (4, 4) placement of the contact frame in that body.
        contact_geoms: limb -> geom id of its contact box.
        robot_geoms: ids of every robot geom that can touch the environment.
        env_geoms: surface label -> geom id.
    """

    model: object
    qpos_index: np.ndarray
    dof_index: np.ndarray
    limb_body: dict[str, int]
    limb_frame: dict[str, np.ndarray]
    contact_geoms: dict[str, int]
    robot_geoms: frozenset[int]
    env_geoms: dict[str, int]

    def qpos(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo qpos of pinocchio configuration ``q`` (quaternion x,y,z,w -> w,x,y,z)."""
        out = np.zeros(self.model.nq)
        out[:3] = q[:3]
        out[3] = q[6]
        out[4:7] = q[3:6]
        out[self.qpos_index] = q[7:]
        return out

    def pinocchio_q(self, qpos: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of MuJoCo ``qpos`` (the inverse of :meth:`qpos`)."""
        q = np.zeros(len(self.qpos_index) + 7)
        q[:3] = qpos[:3]
        q[3:6] = qpos[4:7]
        q[6] = qpos[3]
        q[7:] = qpos[self.qpos_index]
        return q


#: Depth (m) of the convex slab under each face of a mesh or polygon surface in MuJoCo.
TERRAIN_DEPTH = 0.05
#: Depth (m) of the thin convex slab behind each other triangle of a mesh.
TRIANGLE_DEPTH = 0.01


def _convex(spec, name: str, points: np.ndarray, mu: float) -> None:
    """A static convex mesh geom ``name`` of ``points`` (k, 3, world): MuJoCo collides a mesh
    by its convex hull, so every geom given here is convex already."""
    mj = mujoco()
    mesh = spec.add_mesh()
    mesh.name = f"{name}_mesh"
    mesh.uservert = np.asarray(points, float).reshape(-1).tolist()
    g = spec.worldbody.add_geom()
    g.name = name
    g.type = mj.mjtGeom.mjGEOM_MESH
    g.meshname = mesh.name
    g.friction = [mu, 0.0, 0.0]
    g.contype, g.conaffinity, g.condim, g.priority = 0, _ROBOT, 3, 1


def add_terrain(spec, scenario) -> None:
    """The scenario's solids as static MuJoCo geoms (contact ``priority`` over the robot,
    ``condim`` 3, the surface's friction):

    - a box surface: a box geom ``surface_<label>`` of its size and pose;
    - a polygon surface (of the scenario's own, or extracted from a mesh): the convex slab
      ``surface_<label>`` under its face (its thickness, else ``TERRAIN_DEPTH``);
    - the rest of each mesh (risers, walls, what no surface covers): one thin convex slab
      per triangle (``TRIANGLE_DEPTH`` behind it), ``mesh_<label>_<k>``.

    MuJoCo collides a mesh geom by its convex hull: a terrain mesh given whole would fill
    its pits and the floor between its steps. Every geom here is convex, so the simulated
    ground is the real one."""
    import pinocchio as pin

    from scenarios import Surface

    mj = mujoco()
    for s in scenario.surfaces:
        if isinstance(s, Surface):
            g = spec.worldbody.add_geom()
            g.name = f"surface_{s.label}"
            g.type = mj.mjtGeom.mjGEOM_BOX
            g.size = np.asarray(s.size) / 2
            g.pos = s.center
            g.quat = pin.Quaternion(s.rotation).coeffs()[[3, 0, 1, 2]]
            g.friction = [s.mu, 0.0, 0.0]
            g.contype, g.conaffinity, g.condim, g.priority = 0, _ROBOT, 3, 1
            continue
        depth = s.thickness if s.thickness > 0 else TERRAIN_DEPTH
        top = np.asarray(s.vertices)
        _convex(spec, f"surface_{s.label}", np.vstack([top, top - depth * s.normal]), s.mu)
    for m in scenario.meshes:
        T = m.triangles
        rest = [idx for name, idx in m.parts() if name == m.label]
        for k, t in enumerate(T[rest[0]] if rest else ()):
            n = np.cross(t[1] - t[0], t[2] - t[0])
            n /= np.linalg.norm(n)
            _convex(spec, f"mesh_{m.label}_{k}", np.vstack([t, t - TRIANGLE_DEPTH * n]), m.mu)


#: Mesh files MuJoCo reads itself; the others (HyQ's Collada ``.dae``) reach it as the
#: vertices pinocchio loaded (:func:`_add_loaded_meshes`).
MUJOCO_MESHES = (".stl", ".obj", ".msh")
_COLLISION = re.compile(r"<collision\b[^>]*>(?:(?!</collision>).)*?</collision>", re.S)
_INERTIA = re.compile(r"<inertia\b[^>]*/>")


def _urdf_text(robot: Robot) -> str:
    """The URDF for MuJoCo: paths resolved, visuals discarded, the collision elements with
    a mesh MuJoCo cannot decode taken out (added back by :func:`_add_loaded_meshes`), and
    inertias that are not positive definite made diagonal (:func:`_definite`)."""
    text = robot.description.urdf().replace("package://", f"{share_dir()}/")

    def keep(m: re.Match) -> str:
        files = re.findall(r'filename="([^"]+)"', m.group(0))
        return m.group(0) if all(f.lower().endswith(MUJOCO_MESHES) for f in files) else ""

    text = _INERTIA.sub(_definite, _COLLISION.sub(keep, text))
    compiler = '<mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="true"/></mujoco>'
    return text.replace("</robot>", f"{compiler}</robot>", 1)


def _definite(m: re.Match) -> str:
    """An ``<inertia/>`` element as it is, or, when its tensor is not positive definite
    (HyQ's placeholders of 1e-6 kg links: every entry 1e-6), its diagonal alone: MuJoCo
    refuses such a body, pinocchio takes it."""
    values = dict(re.findall(r'(i[xyz]{2})="([^"]+)"', m.group(0)))
    try:
        xx, yy, zz, xy, xz, yz = (float(values[k]) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
    except (KeyError, ValueError):
        return m.group(0)
    if np.linalg.eigvalsh(np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])).min() > 0:
        return m.group(0)
    return f'<inertia ixx="{xx!r}" ixy="0" ixz="0" iyy="{yy!r}" iyz="0" izz="{zz!r}"/>'


def _add_loaded_meshes(spec, robot: Robot, bodies: dict) -> None:
    """Each collision mesh of ``robot`` whose file MuJoCo cannot read, as a mesh geom of the
    vertices pinocchio loaded (MuJoCo collides it by its convex hull), on its joint's body
    (``bodies``: joint name -> MuJoCo body) at pinocchio's placement in that joint's frame."""
    import pinocchio as pin

    for g in robot.collision_model.geometryObjects:
        path = str(getattr(g, "meshPath", "") or "")
        if not path or path.lower().endswith(MUJOCO_MESHES) or not hasattr(g.geometry, "vertices"):
            continue
        mesh = spec.add_mesh()
        mesh.name = f"loaded_{g.name}"
        mesh.uservert = np.asarray(g.geometry.vertices(), float).reshape(-1).tolist()
        geom = bodies[robot.model.names[g.parentJoint]].add_geom()
        geom.name = g.name
        geom.type = mujoco().mjtGeom.mjGEOM_MESH
        geom.meshname = mesh.name
        geom.pos = g.placement.translation
        geom.quat = pin.Quaternion(g.placement.rotation).coeffs()[[3, 0, 1, 2]]
        geom.mass = 0.0


def build_model(robot: Robot, scenario, options: TrialOptions) -> SimModel:
    """The MuJoCo model of ``robot`` among the solids of ``scenario`` (see the module text)."""
    import pinocchio as pin

    mj = mujoco()
    spec = mj.MjSpec.from_string(_urdf_text(robot))
    spec.option.timestep = options.timestep
    spec.option.integrator = mj.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mj.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = options.impratio
    spec.option.noslip_iterations = options.noslip_iterations
    spec.option.gravity = [0.0, 0.0, -9.81]
    root = spec.worldbody.first_body()
    root.add_freejoint()
    by_joint = {j.name: b for b in spec.bodies for j in b.joints}
    by_joint[robot.model.names[1]] = root  # (pinocchio's free flyer)
    _add_loaded_meshes(spec, robot, by_joint)

    end_effector = {g for limb in robot.limbs.values() for g in limb.links}
    # pinocchio names collision geometries <link>_<k>; MuJoCo keeps the URDF link (body) names
    ee_bodies = {g.rsplit("_", 1)[0] for g in end_effector}
    for geom in spec.geoms:
        body = geom.parent.name
        geom.contype = 0 if body in ee_bodies else _ROBOT
        geom.conaffinity = 0
        geom.condim = 3
    for joint in spec.joints:
        if joint.type != mj.mjtJoint.mjJNT_FREE:
            joint.armature = options.armature

    limb_body, limb_frame = {}, {}
    for name, limb in robot.limbs.items():
        frame = robot.model.frames[robot.model.getFrameId(limb.frame)]
        joint_name = robot.model.names[frame.parentJoint]
        body = by_joint[joint_name]
        placement = frame.placement
        box = body.add_geom()
        box.name = f"contact_{name}"
        if limb.ball_radius:  # a ball foot: the ball, centred on its frame
            box.type = mj.mjtGeom.mjGEOM_SPHERE
            box.size = [limb.ball_radius, 0.0, 0.0]
            box.pos = placement.translation
        else:
            half = np.abs(limb.contact_points).max(axis=0)
            t = CONTACT_BOX_THICKNESS / 2
            box.type = mj.mjtGeom.mjGEOM_BOX
            box.size = [half[0], half[1], t]
            box.pos = placement.translation + placement.rotation @ np.array([0.0, 0.0, t])
            box.quat = pin.Quaternion(placement.rotation).coeffs()[[3, 0, 1, 2]]
        box.contype, box.conaffinity, box.condim = _ROBOT, 0, 3
        box.mass = 0.0
        box.group = 3
        limb_body[name] = body.name
        limb_frame[name] = placement.homogeneous
    add_terrain(spec, scenario)
    pin_joints = [robot.model.names[j] for j in range(2, robot.model.njoints)]
    if options.torque_limits:  # the PD in actuators: kp (ctrl - q) - kd qdot, clamped to the limit
        limits = robot.effort_limits
        for name, limit in zip(pin_joints, limits, strict=True):
            act = spec.add_actuator()
            act.name, act.target = f"motor_{name}", name
            act.trntype = mj.mjtTrn.mjTRN_JOINT
            act.gaintype, act.biastype = mj.mjtGain.mjGAIN_FIXED, mj.mjtBias.mjBIAS_AFFINE
            act.gainprm[0] = options.kp
            act.biasprm[:3] = [0.0, -options.kp, -options.kd]
            if np.isfinite(limit):
                act.forcelimited = mj.mjtLimited.mjLIMITED_TRUE
                act.forcerange = [-limit, limit]
    model = spec.compile()

    qpos_index, dof_index = [], []
    for name in pin_joints:
        jid = mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise TrialError(f"joint {name!r} of the pinocchio model is missing from the MuJoCo model")
        qpos_index.append(int(model.jnt_qposadr[jid]))
        dof_index.append(int(model.jnt_dofadr[jid]))
    body_id = {n: mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, b) for n, b in limb_body.items()}
    contact = {n: mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, f"contact_{n}") for n in robot.limbs}
    env = {s.label: mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, f"surface_{s.label}") for s in scenario.surfaces}
    env = {k: v for k, v in env.items() if v >= 0}
    robot_geoms = frozenset(int(i) for i in range(model.ngeom) if model.geom_contype[i] & _ROBOT)
    return SimModel(
        model,
        np.array(qpos_index),
        np.array(dof_index),
        body_id,
        limb_frame,
        contact,
        robot_geoms,
        env,
    )
