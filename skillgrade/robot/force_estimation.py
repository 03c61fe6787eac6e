"""The tool force estimated from joint torques, as on the real arm (paper Sec. V; DESIGN §4, §5).

The paper's Kinova estimates the tool-material force "from the measured joint torques". In static
equilibrium the torque each joint transmits is

    tau = g(q) - J(q)^T W,

with ``g`` the gravity torques of arm and tool (the tool mass is in the model, as a configured
payload is on the real arm) and ``W = (f, m)`` the wrench the environment applies at ``p_control``,
in box-frame axes (``LOCAL_WORLD_ALIGNED``). The estimate inverts this with the minimum-norm
solution ``(J J^T) W = J (g(q) - tau)``, a 6 x 6 solve (faster than ``np.linalg.pinv``, DESIGN §5);
without noise it returns the applied wrench exactly.

Torque sensors are not perfect: :class:`TorqueSensorModel` adds white noise and a slow bias, a
first-order Gauss-Markov drift per joint, so that the force estimate drifts by 10-20 N over minutes
as users of the real arm report (DESIGN §4). Force limits of the grading rules act on this
estimate, never on the true force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import pinocchio as pin

from skillgrade.robot.linalg import solve
from skillgrade.robot.models import ArmModel


@dataclass(frozen=True)
class EstimatedWrench:
    """A wrench on the tool at ``p_control``, box-frame axes.

    Attributes:
        force_n: force exerted by the environment on the tool (N), box frame ``(fx, fy, fz)``.
        moment_nm: moment about ``p_control`` (N m), box frame.
        time_s: time of the torque reading it was estimated from (s).
    """

    force_n: np.ndarray
    moment_nm: np.ndarray
    time_s: float

    @property
    def force_magnitude_n(self) -> float:
        """Norm of :attr:`force_n` (N), the quantity the paper's force limits bound."""
        f = self.force_n
        return math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])


class WrenchEstimator:
    """Recovers the tool wrench from joint torques with the arm's model (own pinocchio data).

    Both directions need the same two terms at ``q``, the Jacobian and the gravity torques
    (:meth:`terms`); a caller that maps a force to torques and estimates it back at the same ``q``,
    as the simulated arm does every control cycle, computes them once and passes them on.
    """

    def __init__(self, arm: ArmModel) -> None:
        self.arm = arm
        self._data = arm.model.createData()

    def terms(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The tool frame's Jacobian (6 x nv, box-frame axes at ``p_control``) and the gravity
        torques of arm and tool (N m) at ``q``."""
        model, data = self.arm.model, self._data
        jac = pin.computeFrameJacobian(model, data, q, self.arm.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
        return jac, pin.computeGeneralizedGravity(model, data, q)

    def joint_torques(
        self, q: np.ndarray, force_n: np.ndarray, moment_nm: np.ndarray | None = None
    ) -> np.ndarray:
        """Joint torques (N m) holding ``q`` against gravity and a wrench applied at ``p_control``.

        ``force_n`` (N) and ``moment_nm`` (N m) are in box-frame axes and act on the tool.
        """
        return self.joint_torques_with(self.terms(q), force_n, moment_nm)

    def joint_torques_with(
        self, terms: tuple[np.ndarray, np.ndarray], force_n: np.ndarray, moment_nm: np.ndarray | None = None
    ) -> np.ndarray:
        """:meth:`joint_torques` with the :meth:`terms` of its configuration."""
        jac, gravity = terms
        wrench = np.zeros(6)
        wrench[:3] = force_n
        if moment_nm is not None:
            wrench[3:] = moment_nm
        return gravity - jac.T @ wrench

    def estimate(self, q: np.ndarray, tau_nm: np.ndarray, time_s: float = 0.0) -> EstimatedWrench:
        """The wrench on the tool (box-frame axes) explaining torques ``tau_nm`` (N m) at ``q``."""
        return self.estimate_with(self.terms(q), tau_nm, time_s)

    def estimate_with(
        self, terms: tuple[np.ndarray, np.ndarray], tau_nm: np.ndarray, time_s: float = 0.0
    ) -> EstimatedWrench:
        """:meth:`estimate` with the :meth:`terms` of its configuration."""
        jac, gravity = terms
        wrench = solve(jac @ jac.T, jac @ (gravity - tau_nm))
        return EstimatedWrench(wrench[:3], wrench[3:], time_s)


@dataclass(frozen=True)
class TorqueSensorSpec:
    """Error model of the joint torque sensors, per joint.

    Attributes:
        noise_std_nm: white noise per reading (N m).
        bias_std_nm: stationary standard deviation of the slow bias (N m).
        bias_time_constant_s: correlation time of the bias (s).

    The Gen3 defaults (0.3 / 0.1 N m noise, 2.0 / 0.6 N m bias on the large / small actuators,
    120 s) give about 2 N of force noise and a 10-20 N standard deviation of the force drift at
    the grading poses of the default placement (``tests/robot/test_force_estimation.py``).
    """

    noise_std_nm: tuple[float, ...] = (0.3, 0.3, 0.3, 0.3, 0.1, 0.1, 0.1)
    bias_std_nm: tuple[float, ...] = (2.0, 2.0, 2.0, 2.0, 0.6, 0.6, 0.6)
    bias_time_constant_s: float = 120.0

    @classmethod
    def ideal(cls, nv: int) -> TorqueSensorSpec:
        """A noise-free, bias-free sensor for ``nv`` joints."""
        return cls((0.0,) * nv, (0.0,) * nv, 1.0)

    @classmethod
    def for_arm(cls, nv: int) -> TorqueSensorSpec:
        """The Gen3 defaults, or for other joint counts large-actuator values on the first
        ``nv - 3`` joints and small-actuator values on the last three."""
        if nv == 7:
            return cls()
        big, small = max(nv - 3, 0), min(3, nv)
        return cls((0.3,) * big + (0.1,) * small, (2.0,) * big + (0.6,) * small)


class TorqueSensorModel:
    """Seeded torque-sensor errors: white noise plus an Ornstein-Uhlenbeck bias (exact update).

    The bias starts at zero (sensors freshly zeroed) and drifts with the spec's time constant.
    Each reading takes two standard normal draws per joint (bias drive, then white noise); they are
    drawn from the generator in blocks of :data:`DRAWS_PER_BLOCK` readings, which is the same
    stream as drawing them reading by reading (numpy fills an array draw after draw), at a
    fraction of the cost per control cycle (issue 12).
    """

    DRAWS_PER_BLOCK = 256

    def __init__(self, spec: TorqueSensorSpec, seed: int = 0) -> None:
        self.spec = spec
        self._rng = np.random.default_rng(seed)
        self._noise = np.asarray(spec.noise_std_nm, dtype=float)
        self._bias_std = np.asarray(spec.bias_std_nm, dtype=float)
        self.bias_nm = np.zeros_like(self._noise)
        self._draws = np.empty((0, 2, self._noise.size))
        self._next_draw = 0
        self._step = (math.nan, 1.0, 0.0)  # (dt_s, decay, sqrt(1 - decay^2)) of the last reading

    def error(self, dt_s: float) -> np.ndarray:
        """Advance the bias by ``dt_s`` (s) and return this reading's torque error (N m)."""
        if dt_s != self._step[0]:
            decay = math.exp(-dt_s / self.spec.bias_time_constant_s)
            self._step = (dt_s, decay, math.sqrt(1.0 - decay * decay))
        _, decay, root = self._step
        if self._next_draw == len(self._draws):
            self._draws = self._rng.standard_normal((self.DRAWS_PER_BLOCK, 2, self._noise.size))
            self._next_draw = 0
        n = self._draws[self._next_draw]
        self._next_draw += 1
        self.bias_nm, error = _sensor_error(self.bias_nm, self._bias_std, self._noise, n, decay, root)
        return error


@numba.njit(cache=True)
def _sensor_error(
    bias: np.ndarray, bias_std: np.ndarray, noise_std: np.ndarray, n: np.ndarray, decay: float, root: float
) -> tuple[np.ndarray, np.ndarray]:
    """The Ornstein-Uhlenbeck bias one step on and the reading's error (N m), from the standard
    normal draws ``n`` (bias drive, white noise): numpy's element-wise operations of the model,
    compiled (a control cycle's worth of them costs numpy ~5 us in calls, issue 12)."""
    new_bias = np.empty_like(bias)
    error = np.empty_like(bias)
    for j in range(bias.size):
        new_bias[j] = decay * bias[j] + (bias_std[j] * root) * n[0, j]
        error[j] = new_bias[j] + noise_std[j] * n[1, j]
    return new_bias, error
