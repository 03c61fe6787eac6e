"""The grading tool's geometry and pose convention (paper Sec. V, Fig. 4).

The paper's tool is a rectangular plate, 15 cm wide (across the grading line) and 10 cm long (along
its own surface). Its pose during a pass is given by the control point and the grading angle:

- ``p_control`` is the centre of the plate's trailing lower edge, the edge in contact with the
  material, at the back of the plate in the travel direction (+x);
- the plate rises from ``p_control`` *towards the travel direction* at the grading angle
  ``theta`` above the horizontal: the point at distance ``s`` along the plate is
  ``p_control + s * (cos(theta), 0, sin(theta))`` for ``0 <= s <= length``;
- the robot holds the plate on its upper face, whose normal is ``(-sin(theta), 0, cos(theta))``;
- the plate may be yawed by ``psi`` about the vertical through ``p_control`` (issue 15: side-casting,
  a grader's blade angle). ``psi = 0`` is the paper's plate, square to the travel direction; a
  positive ``psi`` turns the plate's horizontal normal from +x towards +y, so its edge runs along
  ``(-sin psi, cos psi, 0)``, its end at +y trails behind and the material it casts aside goes to
  +y, the left of +x travel. Every formula above holds in the plate's own vertical plane, the one
  through ``p_control`` along ``(cos psi, sin psi, 0)``.

This reading of Fig. 4 is the one that makes all of the paper's statements hold together: at a low
angle the plate lies over the material *ahead* and would cut a desired profile rising in front of
it (theta_min, Fig. 4a; undercut at a fixed 10 deg, Fig. 7b) and presses a larger contact area
(higher force, Sec. V-A.2); lowering the angle at a summit brings the plate down onto the pile in
front (the force peaks of Fig. 6); at a steep angle the mount and wrist lean back over the material
behind ``p_control`` (theta_max, Fig. 4b); nearly parallel to the surface it is a plasterer's float
(smoothing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ToolGeometry:
    """The grading plate and its mount.

    Attributes:
        width_m: plate extent across the grading line (m); paper: 0.15.
        length_m: plate extent along its own surface (m); paper: 0.10.
        mount_offset_m: distance from the plate's upper face centre to the robot flange, along the
            face normal (m).
        mass_kg: tool mass carried by the flange (kg).
    """

    width_m: float = 0.15
    length_m: float = 0.10
    mount_offset_m: float = 0.05
    mass_kg: float = 0.3

    def __post_init__(self) -> None:
        for name in ("width_m", "length_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive")
        if self.mount_offset_m < 0 or self.mass_kg < 0:
            raise ValueError("mount_offset_m and mass_kg must not be negative")

    def x_reach_m(self, psi_rad: float = 0.0) -> tuple[float, float]:
        """How far (m) the plate reaches behind and ahead of ``p_control`` along x at the yaw
        ``psi_rad`` (rad), at any plate angle: the trailing edge's ends lie ``width/2 sin|psi|``
        to either side of it in x, and the plate rises from that edge by at most its length along
        its normal, ``length cos psi`` in x. A square plate: ``(0, length)``."""
        side = 0.5 * self.width_m * math.sin(abs(psi_rad))
        return side, self.length_m * math.cos(psi_rad) + side


@dataclass(frozen=True)
class ToolPose:
    """Pose of the plate in the box frame.

    Attributes:
        x_m, y_m, z_m: position of ``p_control``, the centre of the trailing lower edge (m).
        theta_rad: grading angle, the plate's rise above the horizontal towards +x (rad).
        psi_rad: yaw about the vertical (rad), 0 = square to the travel direction +x; positive
            turns the plate's normal towards +y, casting material to +y (module docstring).
    """

    x_m: float
    y_m: float
    z_m: float
    theta_rad: float
    psi_rad: float = 0.0

    def toward(self, other: ToolPose, fraction: float) -> ToolPose:
        """The pose ``fraction`` (0..1) of the way to ``other``, linear in (x, y, z, theta, psi)."""
        return ToolPose(
            self.x_m + fraction * (other.x_m - self.x_m),
            self.y_m + fraction * (other.y_m - self.y_m),
            self.z_m + fraction * (other.z_m - self.z_m),
            self.theta_rad + fraction * (other.theta_rad - self.theta_rad),
            self.psi_rad + fraction * (other.psi_rad - self.psi_rad),
        )

    def along_plate(self, s_m: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Box-frame (x, z) of the points at distance ``s_m`` (m) along the plate from p_control."""
        s = np.asarray(s_m, dtype=float)
        return self.x_m + s * math.cos(self.theta_rad), self.z_m + s * math.sin(self.theta_rad)

    def leading_edge(self, geometry: ToolGeometry) -> tuple[float, float]:
        """Box-frame (x, z) of the plate's leading (front, upper) edge centre (m)."""
        x, z = self.along_plate(geometry.length_m)
        return float(x), float(z)

    def lower_surface_height(self, x_m: np.ndarray, geometry: ToolGeometry) -> np.ndarray:
        """Height (m) of the plate's lower surface above each ``x_m``; +inf outside its footprint.

        The footprint along x is ``[x_control, x_control + length * cos(theta)]``; a plate at 90 deg
        has a zero-length footprint at ``x_control``. This is the plate's own vertical plane: for a
        yawed plate (``psi_rad != 0``) read ``x_m`` as the distance along its normal.
        """
        x = np.asarray(x_m, dtype=float)
        reach = geometry.length_m * math.cos(self.theta_rad)
        inside = (x >= self.x_m) & (x <= self.x_m + max(reach, 0.0))
        z = self.z_m + (x - self.x_m) * math.tan(min(self.theta_rad, math.pi / 2 - 1e-9))
        return np.where(inside, z, np.inf)
