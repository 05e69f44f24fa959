"""Building DART worlds: the robot's joint and contact setup, the ground, the world's solvers."""

from __future__ import annotations

import math

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.errors import ModelLoadError
from locoframe.robot import Robot
from locoframe.world import World
from locoframe_dart.engine import dartpy
from locoframe_dart.rotations import _isometry
from locoframe_dart.settings import DartSettings

_DETECTORS = {"dart": dartpy.simulation.CollisionDetectorType.DART,
              "fcl": dartpy.simulation.CollisionDetectorType.FCL,
              "bullet": dartpy.simulation.CollisionDetectorType.BULLET,
              "ode": dartpy.simulation.CollisionDetectorType.ODE}
_LCP_TYPES = {"dantzig": "DantzigBoxedLcpSolver", "pgs": "PgsBoxedLcpSolver"}
_GROUND_NAME = "locoframe_ground"
GROUND_SIZE = (20.0, 20.0, 1.0)  # m, the ground box; its top face is z = 0


def mesh_feet(robot: Robot) -> list[str]:
    """The links of the feet, and of everything mounted below them, that have a collision
    mesh."""
    model = robot.urdf
    children = model.children()
    todo = [f.link for f in robot.spec.feet]
    found = []
    while todo:
        link = todo.pop()
        if any(g.kind == "mesh" for g in getattr(model, "geoms", {}).get(link, ())):
            found.append(link)
        todo += [j.child for j in children.get(link, ())]
    return sorted(found)


def choose_detector(settings: DartSettings, robot: Robot) -> str:
    """The collision detector a world for ``robot`` uses: ``auto`` is fcl when the ground is a
    plane or a foot has a collision mesh, else DART's own; DART's own with a mesh foot is
    refused, because it lets meshes sink into the ground (docs/engines.md §4)."""
    meshes = mesh_feet(robot)
    if settings.collision_detector == "auto":
        return "fcl" if meshes or settings.ground_shape == "plane" else "dart"
    if settings.collision_detector == "dart" and meshes:
        raise ModelLoadError(
            f"{robot.spec_path}: collision_detector 'dart' with collision meshes on the feet "
            f"({', '.join(meshes)}): DART's own detector lets meshes sink into the ground; use "
            "'auto' or 'fcl', or the box feet of `locoframe robot init`")
    return settings.collision_detector


def robot_friction(settings: DartSettings, world: World) -> float:
    """The robot shapes' friction coefficient: DART takes the smaller of the two shapes'
    coefficients at a contact, so where the world sets a larger floor or box μ than the
    settings' ``friction``, the robot gets that μ (each ground shape then rules its contacts)."""
    own = [m for m in (world.friction, *(b.friction for b in world.boxes)) if m is not None]
    return max([settings.friction, *own])


def world_gravity(world: World) -> np.ndarray:
    """The world's gravity vector."""
    return np.array([0.0, 0.0, -GRAVITY]) if world.flat else world.gravity_vector()


def configure_skeleton(skel: dartpy.dynamics.Skeleton, settings: DartSettings,
                       friction: float | None = None) -> None:
    """Joints: position limits only, no damping, spring, friction; contact coefficients
    (``friction``: the shapes' μ, default the settings')."""
    s = settings
    mu = s.friction if friction is None else friction
    inf = math.inf
    for joint in skel.getJoints():
        n = joint.getNumDofs()
        if n == 0 or joint.getType() == "FreeJoint":
            continue
        joint.setActuatorType(dartpy.dynamics.ActuatorType.FORCE)
        joint.setLimitEnforcement(True)
        for i in range(n):
            joint.setVelocityLowerLimit(i, -inf)
            joint.setVelocityUpperLimit(i, inf)
            joint.setForceLowerLimit(i, -inf)
            joint.setForceUpperLimit(i, inf)
            joint.setDampingCoefficient(i, 0.0)
            joint.setSpringStiffness(i, 0.0)
            joint.setCoulombFriction(i, 0.0)
    for bn in skel.getBodyNodes():
        for sn in bn.getShapeNodes():
            if sn.hasDynamicsAspect():
                sn.getDynamicsAspect().setFrictionCoeff(mu)
                sn.getDynamicsAspect().setRestitutionCoeff(s.restitution)
    if s.self_collision:
        skel.enableSelfCollisionCheck()
        skel.disableAdjacentBodyCheck()
    else:
        skel.disableSelfCollisionCheck()


def make_ground(settings: DartSettings, world: World | None = None
                ) -> dartpy.dynamics.Skeleton:
    """A static skeleton: one box welded to the world, top face at z = 0 (or a plane), and the
    world's boxes as more shapes of the same body (so contacts with them are ground contacts).
    """
    s, world = settings, world or World()
    ground = dartpy.dynamics.Skeleton(_GROUND_NAME)
    joint, body = ground.createWeldJointAndBodyNodePair()
    body.setName(_GROUND_NAME)
    if s.ground_shape == "box":
        joint.setTransformFromParentBodyNode(
            _isometry(np.eye(3), np.array([0.0, 0.0, -GROUND_SIZE[2] / 2])))
        geometry = dartpy.dynamics.BoxShape(np.array(GROUND_SIZE))
    else:
        geometry = dartpy.dynamics.PlaneShape(np.array([0.0, 0.0, 1.0]), 0.0)
    floor_mu = s.friction if world.friction is None else world.friction
    _ground_shape(body, geometry, _GROUND_NAME, floor_mu, s.restitution)
    below = -GROUND_SIZE[2] / 2 if s.ground_shape == "box" else 0.0  # the body's origin, z
    for i, box in enumerate(world.boxes):
        sn = _ground_shape(body, dartpy.dynamics.BoxShape(np.array(box.size, dtype=float)),
                           f"{_GROUND_NAME}_box{i}",
                           floor_mu if box.friction is None else box.friction, s.restitution)
        sn.setRelativeTranslation(np.array(box.center) - np.array([0.0, 0.0, below]))
    ground.setMobile(False)
    return ground


def _ground_shape(body: dartpy.dynamics.BodyNode, geometry: dartpy.dynamics.Shape, name: str,
                  friction: float, restitution: float) -> dartpy.dynamics.ShapeNode:
    """A colliding shape of the ground body."""
    shape = body.createShapeNode(geometry, name)
    shape.createVisualAspect()
    shape.createCollisionAspect()
    dyn = shape.createDynamicsAspect()
    dyn.setFrictionCoeff(friction)
    dyn.setRestitutionCoeff(restitution)
    return shape


def make_world(settings: DartSettings, ground: World | None = None) -> dartpy.simulation.World:
    """An empty world: gravity (``ground``'s), time step, collision detector, deactivation and
    LCP solvers."""
    s = settings
    world = dartpy.simulation.World()
    world.setGravity(world_gravity(ground or World()))
    world.setTimeStep(s.timestep)
    world.setCollisionDetector(_DETECTORS[s.collision_detector])
    detector = world.getCollisionDetector()
    if s.collision_detector == "fcl":
        shape = dartpy.collision.FCLCollisionDetector.PrimitiveShape
        detector.setPrimitiveShapeType(shape.PRIMITIVE if s.fcl_primitive_shapes
                                       else shape.MESH)
    deact = world.getDeactivationOptions()
    deact.mEnabled = s.deactivation
    world.setDeactivationOptions(deact)
    solver = world.getConstraintSolver()
    # dartpy cannot construct LCP solvers: the default solver pair is Dantzig with a PGS
    # fallback; PGS alone is that fallback promoted to primary.
    pgs = solver.getSecondaryBoxedLcpSolver()
    if pgs is None or pgs.getType() != "PgsBoxedLcpSolver":
        raise ModelLoadError(f"dartpy {dartpy.__version__}: no PGS solver in the default "
                             "constraint solver")
    pgs.setOption(dartpy.constraint.PgsBoxedLcpSolverOption(s.pgs_iterations,
                                                            s.pgs_tolerance))
    if s.lcp_solver == "pgs":
        solver.setSecondaryBoxedLcpSolver(None)
        solver.setBoxedLcpSolver(pgs)
    elif not s.lcp_fallback:
        solver.setSecondaryBoxedLcpSolver(None)
    if solver.getBoxedLcpSolver().getType() != _LCP_TYPES[s.lcp_solver]:
        raise ModelLoadError(f"dartpy {dartpy.__version__}: cannot select the "
                             f"{s.lcp_solver} LCP solver")
    solver.setSplitImpulseEnabled(s.split_impulse)
    return world
