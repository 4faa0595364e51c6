"""The error budget of every configured source, from the model itself (exact, any mode).

The model is linear and its random sources are independent, so the covariance P(t) of
the whole model is the sum of the covariances of runs with one source on at a time; each
source's row is the 1-sigma of such a run, and the rows add in quadrature to the total,
which is the FMU's ``sigma.*``. Each P(t) is the exact discretisation over [0, t]
(``P(t) = Phi(t) P0 Phi(t)^T + Qd(t)``, :mod:`sinsfmu.discretize`, which reaches long
spans by doubling), so no step size enters.
The deterministic errors (known biases, initial errors) are the mean of the error; they
are not in the 1-sigma total.

Units: attitude phi [rad], velocity [m/s], position [m], per north, east, down axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .discretize import discretise
from .horizontal import HorizontalAccuracy, horizontal_accuracy
from .model import build_system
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


def _covariance_and_mean(params: SinsParameters, t: float) -> tuple[np.ndarray, np.ndarray]:
    """(9x9 covariance, 9 means) of the navigation errors at ``t`` [s], the known biases on."""
    system = build_system(params)
    p0 = system.initial_covariance()
    if t == 0.0:
        p, mean = p0, system.initial_mean
    else:
        d = discretise(system, t)  # long spans by doubling, exactly
        p = d.phi @ p0 @ d.phi.T + d.qd
        u = np.array([params.get(name) for name in KNOWN_BIASES], dtype=float)
        mean = d.phi @ system.initial_mean + d.gamma @ u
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
