"""Continuous-time SINS error model ``dz/dt = F z + B u + G w`` (DESIGN 3.1-3.3).

State vector z, in this order (the order of the per-step normal draws, DESIGN 3.5):

1. attitude error phi [rad]: north, east, down;
2. velocity error [m/s]: north, east, down (down dropped when ``vertical_channel`` = 2);
3. position error [m]: north, east, down (down dropped when ``vertical_channel`` = 2);
4. the sensor bias states of :mod:`sinsfmu.sensors`, in their documented order.

Input u [rad/s, m/s^2]: the deterministic sensor errors held over a step, gyro x y z then
accelerometer x y z (known bias + bias input + noise input). w is unit-intensity white
noise; the columns of G carry the densities, so the noise intensity is ``Qc = G G^T``.

Sign conventions: phi-angle, errors computed minus true; a gyro error eps enters as
``dphi/dt = ... - eps`` and an accelerometer error da as ``ddv/dt = ... + da``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .params import EARTH_RATE, VERTICAL_AIDED, VERTICAL_INERTIAL, SinsParameters, validate
from .sensors import SensorState, sensor_states

ERROR_STATE_NAMES = (
    "attitude_error.north",
    "attitude_error.east",
    "attitude_error.down",
    "velocity_error.north",
    "velocity_error.east",
    "velocity_error.down",
    "position_error.north",
    "position_error.east",
    "position_error.down",
)
"""The nine navigation error states of the full model, named as the FMU's outputs."""

PHI_N, PHI_E, PHI_D, V_N, V_E, V_D, P_N, P_E, P_D = range(9)
N_INPUTS = 6


def known_bias(params: SinsParameters) -> tuple[float, ...]:
    """The known constant biases, the part of u that is not an FMU input: gyro x y z
    [rad/s], then accelerometer x y z [m/s^2]."""
    return params.gyro.bias.as_tuple() + params.accel.bias.as_tuple()


@dataclass(frozen=True)
class LinearSystem:
    """The continuous model for one parameter set.

    Attributes
    ----------
    F : (n, n) system matrix [1/s and mixed units].
    B : (n, 6) input matrix for u = (gyro x y z [rad/s], accel x y z [m/s^2]).
    G : (n, m) noise input matrix for unit white noise; ``G @ G.T`` is the intensity Qc.
    state_names : the n state names in order.
    error_index : for each of the nine :data:`ERROR_STATE_NAMES`, its index in z, or -1
        when the state is held at zero (vertical channel aided).
    sensor_states : the bias states, in order; they occupy z[n_error:].
    initial_mean : (n,) mean of z at t = 0 (the deterministic initial errors).
    initial_sigma : (n,) standard deviation of z at t = 0 (turn-on and Markov biases).
    """

    F: np.ndarray
    B: np.ndarray
    G: np.ndarray
    state_names: tuple[str, ...]
    error_index: np.ndarray
    sensor_states: tuple[SensorState, ...]
    initial_mean: np.ndarray
    initial_sigma: np.ndarray

    @property
    def n_states(self) -> int:
        return self.F.shape[0]

    @property
    def n_error(self) -> int:
        return int(np.count_nonzero(self.error_index >= 0))

    @property
    def noise_intensity(self) -> np.ndarray:
        """Qc = G G^T, the white-noise intensity on z [state unit^2 / s]."""
        return self.G @ self.G.T

    def initial_covariance(self) -> np.ndarray:
        """P at t = 0: independent turn-on and Markov biases, exact initial errors."""
        return np.diag(self.initial_sigma**2)


def navigation_matrix(params: SinsParameters) -> np.ndarray:
    """The 9x9 navigation-error block of F (phi, dv, dp; NED), before any state is dropped."""
    g = float(params.earth.g)
    radius = float(params.earth.radius)
    f = np.zeros((9, 9))
    for k in range(3):
        f[P_N + k, V_N + k] = 1.0
    if params.mode == EARTH_RATE:
        w = float(params.earth.rate)
        s_l, c_l = math.sin(params.latitude), math.cos(params.latitude)
        t_l = s_l / c_l
        f[PHI_N, PHI_E] = -w * s_l
        f[PHI_N, V_E] = 1.0 / radius
        f[PHI_N, P_N] = -w * s_l / radius
        f[PHI_E, PHI_N] = w * s_l
        f[PHI_E, PHI_D] = w * c_l
        f[PHI_E, V_N] = -1.0 / radius
        f[PHI_D, PHI_E] = -w * c_l
        f[PHI_D, V_E] = -t_l / radius
        f[PHI_D, P_N] = -w * c_l / radius
        f[V_N, PHI_E] = g
        f[V_N, V_E] = -2.0 * w * s_l
        f[V_E, PHI_N] = -g
        f[V_E, V_N] = 2.0 * w * s_l
        f[V_E, V_D] = 2.0 * w * c_l
        f[V_D, V_E] = -2.0 * w * c_l
    else:
        f[PHI_N, V_E] = 1.0 / radius
        f[PHI_E, V_N] = -1.0 / radius
        f[V_N, PHI_E] = g
        f[V_E, PHI_N] = -g
    if params.vertical_channel == VERTICAL_INERTIAL:
        f[V_D, P_D] = 2.0 * g / radius
    return f


def build_system(params: SinsParameters, *, check: bool = True) -> LinearSystem:
    """Build ``dz/dt = F z + B u + G w`` for the states the parameters actually use.

    Parameters
    ----------
    params
        The run's parameters (SI units).
    check
        Validate the parameters first (``ValueError`` naming the bad one).
    """
    if check:
        validate(params)
    kept = [
        i for i in range(9) if not (params.vertical_channel == VERTICAL_AIDED and i in (V_D, P_D))
    ]
    error_index = np.full(9, -1, dtype=np.intp)
    error_index[kept] = np.arange(len(kept))
    n_err = len(kept)
    biases = sensor_states(params)
    n = n_err + len(biases)

    F = np.zeros((n, n))
    F[:n_err, :n_err] = navigation_matrix(params)[np.ix_(kept, kept)]
    B = np.zeros((n, N_INPUTS))
    noise_columns: list[np.ndarray] = []

    def error_row(sensor: str, axis: int) -> int:
        return int(error_index[(PHI_N if sensor == "gyro" else V_N) + axis])

    def coupling(sensor: str) -> float:
        return -1.0 if sensor == "gyro" else 1.0

    for sensor, offset in (("gyro", 0), ("accel", 3)):
        white = float(getattr(params, sensor).white_noise)
        for axis in range(3):
            row = error_row(sensor, axis)
            if row < 0:
                continue
            B[row, offset + axis] = coupling(sensor)
            if white > 0.0:
                column = np.zeros(n)
                column[row] = coupling(sensor) * white
                noise_columns.append(column)

    initial_sigma = np.zeros(n)
    for j, state in enumerate(biases):
        index = n_err + j
        row = error_row(state.sensor, state.axis)
        if row >= 0:
            F[row, index] = coupling(state.sensor)
        F[index, index] = -state.decay_rate
        initial_sigma[index] = state.initial_sigma
        if state.drive_density > 0.0:
            column = np.zeros(n)
            column[index] = state.drive_density
            noise_columns.append(column)

    G = np.column_stack(noise_columns) if noise_columns else np.zeros((n, 0))
    initial_mean = np.zeros(n)
    init = params.init
    initial_nav = (
        init.attitude_error.as_tuple()
        + init.velocity_error.as_tuple()
        + init.position_error.as_tuple()
    )
    for i in kept:
        initial_mean[error_index[i]] = float(initial_nav[i])
    names = tuple(ERROR_STATE_NAMES[i] for i in kept) + tuple(s.name for s in biases)
    return LinearSystem(
        F=F,
        B=B,
        G=G,
        state_names=names,
        error_index=error_index,
        sensor_states=tuple(biases),
        initial_mean=initial_mean,
        initial_sigma=initial_sigma,
    )
