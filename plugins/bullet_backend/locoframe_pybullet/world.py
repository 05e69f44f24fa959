"""Building the PyBullet world: the ground plane and the robot, every setting applied."""

from __future__ import annotations

from locoframe.backend import GRAVITY
from locoframe.errors import ModelLoadError
from locoframe.robot import Robot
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


def build_world(client: int, settings: PybulletSettings, robot: Robot) -> tuple[int, int]:
    """An empty world with the ground and the robot, every setting applied: (ground, robot) ids.

    Resets the simulation of ``client`` first, so it also rebuilds the world on reset.
    """
    c, s = client, settings
    p.resetSimulation(physicsClientId=c)
    p.setGravity(0.0, 0.0, -GRAVITY, physicsClientId=c)
    p.setTimeStep(s.timestep, physicsClientId=c)
    p.setPhysicsEngineParameter(
        numSubSteps=0, numSolverIterations=s.solver_iterations,
        solverResidualThreshold=s.solver_residual_threshold, erp=s.erp,
        contactERP=s.contact_erp, frictionERP=s.friction_erp, globalCFM=s.global_cfm,
        useSplitImpulse=int(s.split_impulse),
        splitImpulsePenetrationThreshold=s.split_impulse_threshold,
        deterministicOverlappingPairs=1, physicsClientId=c)
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=c)
    ground = p.createMultiBody(0, plane, physicsClientId=c)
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
    p.changeDynamics(ground, -1, lateralFriction=1.0, rollingFriction=0.0,
                     spinningFriction=0.0, restitution=1.0, physicsClientId=c,
                     **({} if s.contact_stiffness is None else
                        {"contactStiffness": _RIGID, "contactDamping": 0.0}))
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
