"""The error budget of every configured source, from the model itself (exact, any mode).

The model is linear and its random sources are independent, so the covariance P(t) of
the whole model is the sum of the covariances of runs with one source on at a time; each
source's row is the 1-sigma of such a run, and the rows add in quadrature to the total,
which is the FMU's ``sigma.*``. Each P(t) is the exact discretisation over [0, t]
(``P(t) = Phi(t) P0 Phi(t)^T + Qd(t)``, :mod:`sinsfmu.discretize`, reached by doubling
for long t), so no step size enters.
The deterministic errors (known biases, initial errors) are the mean of the error; they
are not in the 1-sigma total.

Units: attitude phi [rad], velocity [m/s], position [m], per north, east, down axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .discretize import discretise
from .horizontal import HorizontalAccuracy, horizontal_accuracy
from .model import LinearSystem, build_system
from .params import SinsParameters, validate

SOURCES: dict[str, str] = {
    "gyro.arw": "gyro white noise (ARW)",
    "gyro.turn_on_bias_sigma": "gyro turn-on bias",
    "gyro.markov_bias_sigma": "gyro Gauss-Markov bias",
    "gyro.rate_random_walk": "gyro rate random walk",
    "accel.vrw": "accel white noise (VRW)",
    "accel.turn_on_bias_sigma": "accel turn-on bias",
    "accel.markov_bias_sigma": "accel Gauss-Markov bias",
    "accel.random_walk": "accel random walk",
}
"""The random sources, by the parameter that switches each on (a zero turns it off)."""

KNOWN_BIASES = tuple(f"{s}.bias.{a}" for s in ("gyro", "accel") for a in "xyz")
INITIAL_ERRORS = tuple(
    f"init.{kind}.{axis}"
    for kind in ("attitude_error", "velocity_error", "position_error")
    for axis in ("north", "east", "down")
)
QUANTITIES = ("attitude", "velocity", "position")
AXES = ("north", "east", "down")


@dataclass(frozen=True)
class ErrorBudget:
    """The budget at one time ``t`` [s].

    ``sources`` maps each configured source's parameter name to the 1-sigma (9,) of the
    nine errors (phi NED [rad], dv NED [m/s], dp NED [m]) with that source alone on;
    ``total`` is the 1-sigma of the whole model; ``known_bias`` and ``initial_errors`` the
    (signed) mean errors from the known biases and from the initial errors;
    ``horizontal`` the horizontal position figures of the whole model.
    """

    t: float
    sources: dict[str, np.ndarray]
    total: np.ndarray
    known_bias: np.ndarray
    initial_errors: np.ndarray
    horizontal: HorizontalAccuracy


def configured_sources(params: SinsParameters) -> list[str]:
    """The random sources that ``params`` switches on, in :data:`SOURCES` order."""
    return [name for name in SOURCES if float(params.get(name)) > 0.0]


def only(params: SinsParameters, source: str | None) -> SinsParameters:
    """A copy of ``params`` with every random source but ``source`` off (None: all off)."""
    alone = params.copy()
    for name in SOURCES:
        if name != source:
            alone.set(name, 0.0)
    return alone


LONGEST_STEP = 60.0
"""Longest step [s] discretised at once: longer spans are reached by doubling."""


def _over(system: LinearSystem, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Phi, Gamma, Qd) over ``t`` [s] > 0: one exact step of ``t / 2^k``, doubled k times.

    Van Loan's exponential grows like exp(t / tau) in its -F block for a state decaying with
    time constant tau, so one step of hours loses Qd to cancellation (measured: negative
    variances at t = 3600 s with tau = 100 s). Doubling, ``Qd(2h) = Phi Qd Phi^T + Qd``,
    ``Gamma(2h) = Phi Gamma + Gamma``, ``Phi(2h) = Phi^2``, is exact and stays accurate.
    """
    decay = max([1.0 / LONGEST_STEP, *(-np.diag(system.F))])
    k = max(0, math.ceil(math.log2(t * decay))) if t * decay > 1.0 else 0
    d = discretise(system, t / 2.0**k)
    phi, gamma, qd = d.phi, d.gamma, d.qd
    for _ in range(k):
        qd = phi @ qd @ phi.T + qd
        gamma = phi @ gamma + gamma
        phi = phi @ phi
    return phi, gamma, 0.5 * (qd + qd.T)


def _covariance_and_mean(params: SinsParameters, t: float) -> tuple[np.ndarray, np.ndarray]:
    """(9x9 covariance, 9 means) of the navigation errors at ``t`` [s], the known biases on."""
    system = build_system(params)
    p0 = system.initial_covariance()
    if t == 0.0:
        p, mean = p0, system.initial_mean
    else:
        phi, gamma, qd = _over(system, t)
        p = phi @ p0 @ phi.T + qd
        u = np.array([params.get(name) for name in KNOWN_BIASES], dtype=float)
        mean = phi @ system.initial_mean + gamma @ u
    kept = np.flatnonzero(system.error_index >= 0)
    index = system.error_index[kept]
    cov, mu = np.zeros((9, 9)), np.zeros(9)
    cov[np.ix_(kept, kept)] = p[np.ix_(index, index)]
    mu[kept] = mean[index]
    return cov, mu


def error_covariance(params: SinsParameters, t: float) -> np.ndarray:
    """9x9 covariance of the navigation errors of the whole model at ``t`` [s]."""
    return _covariance_and_mean(params, t)[0]


def error_budget(params: SinsParameters, t: float) -> ErrorBudget:
    """The budget of ``params`` at ``t`` [s] (>= 0); ValueError for bad parameters."""
    validate(params)
    if not t >= 0.0:
        raise ValueError(f"the budget time must be >= 0 s, got {t!r}")
    sources = {}
    for name in configured_sources(params):
        cov, _ = _covariance_and_mean(only(params, name), t)
        sources[name] = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    total_cov, mean = _covariance_and_mean(params, t)
    no_bias = params.copy()
    for name in KNOWN_BIASES:
        no_bias.set(name, 0.0)
    _, initial = _covariance_and_mean(only(no_bias, None), t)
    return ErrorBudget(
        t=float(t),
        sources=sources,
        total=np.sqrt(np.clip(np.diag(total_cov), 0.0, None)),
        known_bias=mean - initial,
        initial_errors=initial,
        horizontal=horizontal_accuracy(total_cov[6:8, 6:8]),
    )
