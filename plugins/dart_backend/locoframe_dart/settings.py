"""The DART backend's settings (those that change results)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from locoframe.backend import BackendSettings


class DartSettings(BackendSettings):
    """DART settings that change results."""

    friction: float = Field(1.0, ge=0, description="Coulomb friction coefficient (all shapes)")
    restitution: float = Field(0.0, ge=0, le=1, description="restitution coefficient")
    collision_detector: Literal["auto", "dart", "fcl", "bullet", "ode"] = Field(
        "auto", description="DART's collision detector; auto: fcl if a foot has a collision "
        "mesh (DART's own lets meshes sink into the ground) or the ground is a plane, else dart")
    ground_shape: Literal["box", "plane"] = Field(
        "box", description="ground collision shape (plane: not with the dart detector)")
    fcl_primitive_shapes: bool = Field(
        True, description="fcl only: primitive shapes (True) or their meshes (False)")
    lcp_solver: Literal["dantzig", "pgs"] = Field("dantzig", description="boxed LCP solver")
    lcp_fallback: bool = Field(True, description="retry with PGS when the primary solver fails")
    pgs_iterations: int = Field(30, gt=0, description="PGS iteration limit (primary or fallback)")
    pgs_tolerance: float = Field(1e-6, gt=0, description="PGS absolute delta-x tolerance")
    contact_erp: float = Field(0.01, ge=0, le=1,
                               description="contact error reduction (penetration) parameter")
    contact_cfm: float = Field(
        5e-3, ge=1e-9, le=1,
        description="contact constraint force mixing; > DART's 1e-5 keeps loaded contacts "
        "slightly penetrating, so an edge-supported foot does not drop out of contact")
    contact_error_allowance: float = Field(0.0, ge=0, description="penetration left alone, m")
    split_impulse: bool = Field(False, description="position correction by split impulse")
    deactivation: bool = Field(False, description="let resting bodies sleep (changes results)")
    self_collision: bool = Field(False, description="robot links collide with each other")

    @model_validator(mode="after")
    def _plane_needs_a_plane_detector(self) -> DartSettings:
        if self.ground_shape == "plane" and self.collision_detector == "dart":
            raise ValueError("ground_shape 'plane' needs collision_detector auto, fcl, bullet or "
                             "ode (DART's own detector has no plane collisions)")
        return self
