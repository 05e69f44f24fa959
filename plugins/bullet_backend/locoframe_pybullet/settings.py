"""The PyBullet backend's settings (those that change results)."""

from __future__ import annotations

from pydantic import Field, model_validator

from locoframe.backend import BackendSettings


class PybulletSettings(BackendSettings):
    """PyBullet settings that change results (defaults: PyBullet 3.2's own, except friction)."""

    friction: float = Field(1.0, ge=0, description="lateral (Coulomb) friction coefficient")
    rolling_friction: float = Field(0.0, ge=0, description="rolling friction coefficient")
    spinning_friction: float = Field(0.0, ge=0, description="torsional friction coefficient")
    restitution: float = Field(0.0, ge=0, le=1, description="coefficient of restitution")
    contact_stiffness: float | None = Field(
        None, gt=0, description="contact spring, N/m (None: PyBullet's rigid contact)")
    contact_damping: float | None = Field(
        None, ge=0, description="contact damper, N s/m (None: PyBullet's rigid contact)")
    solver_iterations: int = Field(50, gt=0, description="numSolverIterations")
    solver_residual_threshold: float = Field(
        1e-7, ge=0, description="solver stops when the least-squares residual is below this")
    erp: float = Field(0.2, ge=0, le=1, description="non-contact ERP (joint limits)")
    contact_erp: float = Field(0.08, ge=0, le=1, description="contact ERP")
    friction_erp: float = Field(0.2, ge=0, le=1, description="friction anchor ERP")
    global_cfm: float = Field(0.0, ge=0, description="constraint force mixing")
    split_impulse: bool = Field(True, description="penetration recovery outside the velocities")
    split_impulse_threshold: float = Field(
        -0.04, le=0, description="penetration (m, negative) below which split impulse applies")
    max_joint_velocity: float = Field(
        100.0, gt=0, description="Bullet clamps every joint speed to this, rad/s")
    self_collision: bool = Field(False, description="robot links collide with each other")

    @model_validator(mode="after")
    def _stiffness_with_damping(self) -> PybulletSettings:
        if (self.contact_stiffness is None) != (self.contact_damping is None):
            raise ValueError("contact_stiffness and contact_damping go together: give both "
                             "(a soft contact) or neither (PyBullet's rigid contact)")
        return self
