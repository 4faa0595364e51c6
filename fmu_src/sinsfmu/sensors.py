"""Sensor error sources as states of the linear error model (DESIGN 3.3).

Each axis of each sensor may carry three stochastic bias states, added only when their
parameter is positive (a zero sigma adds no state):

- ``turn_on_bias``: a random constant per run, N(0, sigma^2) at t = 0, no dynamics;
- ``markov_bias``: first-order Gauss-Markov, ``db/dt = -b/tau + sqrt(2 sigma^2/tau) w``,
  started from its stationary distribution N(0, sigma^2);
- ``random_walk``: ``db/dt = q w``, started at 0.

White noise (ARW, VRW) adds no state: it drives the attitude and velocity errors directly.
The known bias and the FMU's bias and noise inputs are deterministic inputs, not states.

State order, which is also the order of the initial random draws (DESIGN 3.5):
turn-on biases (gyro x y z, then accelerometer x y z), then Gauss-Markov biases (same
order), then random walks (same order).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from .params import AccelErrors, GyroErrors, SinsParameters

SENSORS = ("gyro", "accel")
AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Source:
    """One per-axis stochastic error source: the declaration the rest is derived from.

    ``present_if`` is the sensor parameter (its model concept, e.g. ``markov_bias_sigma``)
    whose value > 0 adds the state; ``initial_sigma`` names the parameter that is its
    sigma at t = 0, when it is drawn at reset (None: starts at 0, no draw). ``equations``
    gives (decay rate [1/s], drive density [unit/s^0.5], initial sigma) from the sensor's
    parameters; its C twin is the matching case of ``sensor_states`` in sins_model.c.
    """

    name: str
    present_if: str
    initial_sigma: str | None
    equations: Callable[[GyroErrors | AccelErrors], tuple[float, float, float]]


def _turn_on_bias(group: GyroErrors | AccelErrors) -> tuple[float, float, float]:
    return 0.0, 0.0, float(group.turn_on_bias_sigma)


def _markov_bias(group: GyroErrors | AccelErrors) -> tuple[float, float, float]:
    sigma, tau = float(group.markov_bias_sigma), float(group.markov_bias_time)
    return 1.0 / tau, sigma * math.sqrt(2.0 / tau), sigma


def _random_walk(group: GyroErrors | AccelErrors) -> tuple[float, float, float]:
    return 0.0, float(group.random_walk), 0.0


SOURCE_TABLE: tuple[Source, ...] = (
    Source("turn_on_bias", "turn_on_bias_sigma", "turn_on_bias_sigma", _turn_on_bias),
    Source("markov_bias", "markov_bias_sigma", "markov_bias_sigma", _markov_bias),
    Source("random_walk", "random_walk", None, _random_walk),
)
"""The sources in state (and draw) order; the C enum SINS_SOURCE_* is generated from it."""
SOURCES = tuple(s.name for s in SOURCE_TABLE)


@dataclass(frozen=True)
class SensorState:
    """One stochastic bias state of one sensor axis.

    Attributes
    ----------
    name
        ``"<sensor>.<source>.<axis>"``, e.g. ``"gyro.markov_bias.x"``.
    sensor
        ``"gyro"`` (state in rad/s) or ``"accel"`` (state in m/s^2).
    source
        A name of :data:`SOURCES`.
    axis
        0, 1, 2 for x, y, z.
    decay_rate
        1/tau of a Gauss-Markov state, 0 otherwise [1/s].
    drive_density
        Density of the white noise driving the state [unit/s^0.5]; 0 for a turn-on bias.
    initial_sigma
        Standard deviation of the state at t = 0 [state unit]; 0 for a random walk.
    """

    name: str
    sensor: str
    source: str
    axis: int
    decay_rate: float
    drive_density: float
    initial_sigma: float


def concept_value(group: GyroErrors | AccelErrors, concept: str) -> float:
    """A sensor parameter by its model concept (``white_noise``, ``random_walk`` ...)."""
    return float(getattr(group, concept))


def sensor_states(params: SinsParameters) -> list[SensorState]:
    """The bias states the parameters call for, in the documented state order."""
    states: list[SensorState] = []
    for source in SOURCE_TABLE:
        for sensor in SENSORS:
            group = getattr(params, sensor)
            if not concept_value(group, source.present_if) > 0.0:
                continue  # a zero sigma adds no state
            decay, drive, sigma = source.equations(group)
            for axis, axis_name in enumerate(AXES):
                states.append(
                    SensorState(
                        f"{sensor}.{source.name}.{axis_name}",
                        sensor,
                        source.name,
                        axis,
                        decay,
                        drive,
                        sigma,
                    )
                )
    return states


def sensor_parameter_name(sensor: str, concept: str) -> str:
    """The FMU parameter of ``sensor`` that is ``concept`` (``gyro``, ``white_noise`` ->
    ``gyro.arw``)."""
    from .params import PARAMETER_SPECS

    path = f"{sensor}.{concept}"
    (name,) = [p.name for p in PARAMETER_SPECS if p.c_path == path]
    return name


def initial_draw_dependencies(sensor: str) -> tuple[str, ...]:
    """Parameters that a ``sensor`` bias state's value at t = 0 depends on.

    The states drawn at reset take one normal each, in state order, from one stream: a
    state's draw depends on its own sigma and on whether every state drawn before it is
    present. So the value at t = 0 of ``sensor``'s bias states depends on the presence
    parameter of every drawn source of any sensor that comes before (or is) one of its own
    drawn sources, plus ``seed`` and ``noise_enabled``.
    """
    order = [(source, s) for source in SOURCE_TABLE if source.initial_sigma for s in SENSORS]
    last = max((i for i, (_, s) in enumerate(order) if s == sensor), default=-1)
    names = {sensor_parameter_name(s, src.present_if) for src, s in order[: last + 1]}
    names.update(
        sensor_parameter_name(s, src.initial_sigma)
        for src, s in order[: last + 1]
        if s == sensor and src.initial_sigma
    )
    return tuple(sorted(names)) + (("seed", "noise_enabled") if names else ())
