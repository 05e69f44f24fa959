"""Building the PyBullet world: the ground plane (with the world's static boxes as fixed links
of the ground body, so that one ``getContactPoints`` sees them) and the robot, every setting
applied (docs/physics.md §5)."""

from __future__ import annotations

from locoframe.backend import GRAVITY
from locoframe.errors import ModelLoadError
from locoframe.robot import Robot
from locoframe.world import World
from locoframe_pybullet.engine import p
from locoframe_pybullet.settings import PybulletSettings

#: Mass given to links without ``<inertial>`` (PyBullet would give them 1 kg); they are left out
#: of the snapshot's bodies.
_MASSLESS_KG = 1e-9
#: Bullet's default contact stiffness (BT_LARGE_FLOAT): rigid, in series with the robot's.
_RIGID = 1e18


def link_name(client: int, rid: int, link: int) -> str:
    """The URDF name of PyBullet link ``link`` of body ``rid`` (-1: the base link)."""
    if link < 0:
        return p.getBodyInfo(rid, physicsClientId=client)[0].decode()
    return p.getJointInfo(rid, link, physicsClientId=client)[12].decode()


def set_gravity(client: int, world: World) -> None:
    """The world's gravity."""
    g = (0.0, 0.0, -GRAVITY) if world.flat else world.gravity
    p.setGravity(*g, physicsClientId=client)


def set_ground_friction(client: int, ground: int, settings: PybulletSettings,
                        world: World) -> None:
    """The floor's and boxes' lateral friction: Bullet multiplies the two bodies'
    coefficients, so the ground gets μ / (the robot's ``friction``) where the world sets μ, and
    1 (neutral) where it does not."""
    own = [world.friction, *(b.friction for b in world.boxes)]
    for link, mu in zip(range(-1, len(world.boxes)), own, strict=True):
        base = world.friction if mu is None else mu
        ratio = 1.0 if base is None else (base / settings.friction if settings.friction else 0.0)
        p.changeDynamics(ground, link, lateralFriction=ratio, physicsClientId=client)


def _ground_body(client: int, world: World) -> int:
    """The ground: a plane, the world's boxes fixed links of it."""
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    if not world.boxes:
        return p.createMultiBody(0, plane, physicsClientId=client)
    shapes = [p.createCollisionShape(p.GEOM_BOX, halfExtents=[e / 2 for e in b.size],
                                     physicsClientId=client) for b in world.boxes]
    n = len(shapes)
    return p.createMultiBody(
        0, plane, linkMasses=[0.0] * n, linkCollisionShapeIndices=shapes,
        linkVisualShapeIndices=[-1] * n, linkPositions=[list(b.center) for b in world.boxes],
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkInertialFramePositions=[[0.0, 0.0, 0.0]] * n,
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkParentIndices=[0] * n, linkJointTypes=[p.JOINT_FIXED] * n,
        linkJointAxis=[[0.0, 0.0, 1.0]] * n, physicsClientId=client)


def build_world(client: int, settings: PybulletSettings, robot: Robot,
                world: World | None = None) -> tuple[int, int]:
    """An empty world with the ground and the robot, every setting applied: (ground, robot) ids.

    Resets the simulation of ``client`` first, so it also rebuilds the world on reset.
    """
    c, s, world = client, settings, world or World()
    p.resetSimulation(physicsClientId=c)
    set_gravity(c, world)
    p.setTimeStep(s.timestep, physicsClientId=c)
    p.setPhysicsEngineParameter(
        numSubSteps=0, numSolverIterations=s.solver_iterations,
        solverResidualThreshold=s.solver_residual_threshold, erp=s.erp,
        contactERP=s.contact_erp, frictionERP=s.friction_erp, globalCFM=s.global_cfm,
        useSplitImpulse=int(s.split_impulse),
        splitImpulsePenetrationThreshold=s.split_impulse_threshold,
        deterministicOverlappingPairs=1, physicsClientId=c)
    ground = _ground_body(c, world)
    flags = p.URDF_USE_INERTIA_FROM_FILE
    if s.self_collision:
        flags |= p.URDF_USE_SELF_COLLISION
    path = robot.engine_urdf_path  # a URDF normalised for engines (locoframe.model)
    try:
        rid = p.loadURDF(str(path), useFixedBase=False, flags=flags, physicsClientId=c)
    except p.error as exc:
        raise ModelLoadError(f"{path}: PyBullet cannot load it: {exc}") from exc
    nlinks = p.getNumJoints(rid, physicsClientId=c)
    p.setJointMotorControlArray(rid, list(range(nlinks)), p.VELOCITY_CONTROL,
                                forces=[0.0] * nlinks, physicsClientId=c)
    # Bullet combines the two bodies' coefficients (friction and restitution multiply,
    # rolling/spinning friction r0 f1 + r1 f0, stiffness in series, damping adds): the robot
    # carries the settings and the ground is neutral.
    for link in range(-1, len(world.boxes)):
        p.changeDynamics(ground, link, lateralFriction=1.0, rollingFriction=0.0,
                         spinningFriction=0.0, restitution=1.0, physicsClientId=c,
                         **({} if s.contact_stiffness is None else
                            {"contactStiffness": _RIGID, "contactDamping": 0.0}))
    if world.friction is not None or any(b.friction is not None for b in world.boxes):
        set_ground_friction(c, ground, s, world)
    contact = ({} if s.contact_stiffness is None else
               {"contactStiffness": s.contact_stiffness, "contactDamping": s.contact_damping})
    p.changeDynamics(rid, -1, maxJointVelocity=s.max_joint_velocity, physicsClientId=c)
    inertials = robot.urdf.inertials
    for link in range(-1, nlinks):
        p.changeDynamics(rid, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                         lateralFriction=s.friction, rollingFriction=s.rolling_friction,
                         spinningFriction=s.spinning_friction, restitution=s.restitution,
                         physicsClientId=c, **contact)
        if link_name(c, rid, link) not in inertials:
            p.changeDynamics(rid, link, mass=_MASSLESS_KG,
                             localInertiaDiagonal=[_MASSLESS_KG * 1e-4] * 3,
                             physicsClientId=c)
    return ground, rid
