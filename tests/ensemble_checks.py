"""Chi-square checks of an ensemble's sample statistics against a predicted covariance.

Shared by the Monte Carlo tests of the library, the FMU and the CLI. Every check here is
used with enough runs that it rejects a prediction off by 10 % in sigma: each test that
uses one also shows it failing for the prediction scaled by 0.9 and by 1.1
(:func:`assert_rejects_ten_percent`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from scipy.stats import chi2

CONFIDENCE = 0.999


def variance_ratio_bounds(runs: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Two-sided bounds of s^2/sigma^2 for a normal sample of ``runs`` (mean estimated)."""
    dof = runs - 1
    alpha = 1.0 - confidence
    return chi2.ppf(alpha / 2, dof) / dof, chi2.ppf(1 - alpha / 2, dof) / dof


def assert_matches_covariance(errors: np.ndarray, sigma: np.ndarray, label: str) -> None:
    """errors (k, runs) against predicted sigma (k,): every active state within bounds."""
    lo, hi = variance_ratio_bounds(errors.shape[1])
    active = sigma > 0
    assert np.any(active), label
    ratio = np.var(errors[active], axis=1, ddof=1) / sigma[active] ** 2
    assert np.all((ratio > lo) & (ratio < hi)), f"{label}: s^2/sigma^2 = {ratio}, [{lo}, {hi}]"


def assert_matches_full_covariance(
    errors: np.ndarray, cov: np.ndarray, label: str, mean: np.ndarray | None = None
) -> None:
    """Mahalanobis test of the full covariance (correlations included): sum d^2 ~ chi2.

    ``errors`` (k, runs) are whitened by ``cov`` (k, k) about ``mean`` (k,; 0 if None);
    states with zero variance and directions the covariance does not reach are left out.
    """
    active = np.flatnonzero(np.diag(cov) > 0)
    assert active.size, label
    c = cov[np.ix_(active, active)]
    e = errors[active] - (0.0 if mean is None else mean[active][:, None])
    scale = np.sqrt(np.diag(c))
    corr = c / np.outer(scale, scale)
    w, v = np.linalg.eigh(corr)
    keep = w > 1e-9 * w.max()
    z = (v[:, keep].T @ (e / scale[:, None])) / np.sqrt(w[keep])[:, None]
    total = float(np.sum(z**2))
    dof = z.size
    alpha = 1.0 - CONFIDENCE
    low, high = chi2.ppf(alpha / 2, dof), chi2.ppf(1 - alpha / 2, dof)
    assert low < total < high, f"{label}: chi2 {total:.1f} not in ({low:.1f}, {high:.1f})"


def assert_rejects_ten_percent(check: Callable[[float], None]) -> None:
    """``check(scale)`` passes at scale 1 and fails with the prediction's sigma x 0.9, x 1.1."""
    check(1.0)
    for scale in (0.9, 1.1):
        with pytest.raises(AssertionError):
            check(scale)
