"""PNG plots of FMU runs and ensembles (matplotlib, Agg backend, imported inside functions).

The figure a user reads at a glance: one row per quantity (attitude, velocity, position),
the horizontal axes (north, east) and the vertical one (down: heading for attitude) in
panels of their own, so an 800 m horizontal error does not flatten a 2 m vertical one.
Envelopes that are equal by symmetry (north and east in the Schuler model) are drawn once.
One legend for the figure, units typeset (deg/√h), the parameters in a caption. SI values
are shown in the variables' display units.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .display import describe_parameters, to_display, typeset_unit, unit_label
from .params import SinsParameters
from .simulate import SimulationResult

ROWS = (
    ("attitude", "attitude_error"),
    ("velocity", "velocity_error"),
    ("position", "position_error"),
)
COLUMNS = (("north", "east"), ("down",))
COLUMN_TITLES = ("horizontal: north, east", "vertical: down (heading for attitude)")
COLOURS = {"north": "tab:blue", "east": "tab:orange", "down": "tab:green"}
ENVELOPE = "0.35"
"""Grey of an envelope shared by the axes of a panel."""


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _caption(params: SinsParameters) -> str:
    items = []
    for item in describe_parameters(params):  # "name = value unit": typeset the unit
        words = item.split(" ")
        if len(words) == 4:
            words[3] = typeset_unit(words[3])
        items.append(" ".join(words))
    return "\n".join(textwrap.wrap("Parameters: " + "; ".join(items), 150))


def _layout(heading: str, params: SinsParameters) -> tuple[Any, Any]:
    plt = _pyplot()
    fig, panels = plt.subplots(
        3, 2, figsize=(12, 10), sharex=True, gridspec_kw={"width_ratios": (3, 2)}
    )
    for col, title in enumerate(COLUMN_TITLES):
        panels[0, col].set_title(title, fontsize=10)
        panels[-1, col].set_xlabel("time [s]")
    for row in panels:
        for ax in row:
            ax.grid(True, alpha=0.3)
    fig.suptitle(heading, fontsize=11)
    fig.text(0.5, 0.01, _caption(params), ha="center", va="bottom", fontsize=8)
    return plt, fig


SHARED_WITHIN = 0.01
"""Envelopes of a panel's axes within 1 % of each other are drawn once (the largest)."""


def _shared(sigmas: list[np.ndarray]) -> bool:
    """The axes of a panel have one envelope, to the eye (equal by symmetry or nearly)."""
    return all(np.allclose(s, sigmas[0], rtol=SHARED_WITHIN, atol=0.0) for s in sigmas[1:])


def _legend(fig: Any) -> None:
    """One legend for the figure: each label once, in the order the panels drew them."""
    handles, labels = [], []
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    fig.legend(handles, labels, loc="upper center", ncol=6, fontsize=8, bbox_to_anchor=(0.5, 0.955))


def _finish(plt: Any, fig: Any, path: Path | str) -> Path:
    fig.tight_layout(rect=(0.0, 0.04, 1.0, 0.93))
    fig.savefig(path, dpi=100, format="png")
    plt.close(fig)
    return Path(path)


def _each_panel(fig: Any, draw: Callable[[Any, str, str, tuple[str, ...]], str]) -> None:
    """Call ``draw(ax, quantity, error, axes)`` for every panel; it returns the unit."""
    panels = np.reshape(fig.axes, (3, 2))
    for (quantity, error), row in zip(ROWS, panels, strict=True):
        for axes, ax in zip(COLUMNS, row, strict=True):
            unit = draw(ax, quantity, error, axes)
            ax.set_ylabel(f"{quantity} [{unit}]")


def simulation_figure(result: SimulationResult, heading: str = "") -> tuple[Any, Any]:
    """(pyplot, figure) of one run: sampled errors with their 1- and 3-sigma envelopes."""
    head = heading or f"SinsErrors FMU run, seed {result.params.seed}, step {result.step:g} s"
    plt, fig = _layout(head, result.params)
    t = result.time

    def draw(ax: Any, quantity: str, error: str, axes: tuple[str, ...]) -> str:
        sigmas = [
            to_display(f"sigma.{quantity}.{a}", result.outputs[f"sigma.{quantity}.{a}"])
            for a in axes
        ]
        shared = _shared(sigmas)
        envelopes = [np.max(sigmas, axis=0)] if shared else sigmas
        for axis in axes:
            value = to_display(f"{error}.{axis}", result.outputs[f"{error}.{axis}"])
            ax.plot(t, value, color=COLOURS[axis], lw=1.0, label=f"{axis} error")
        for axis, sigma in zip(axes, envelopes, strict=False):
            colour, who = (ENVELOPE, "") if shared else (COLOURS[axis], f"{axis} ")
            for k, style in ((1, "--"), (3, ":")):
                ax.plot(t, k * sigma, color=colour, lw=0.9, ls=style, label=f"{who}±{k}σ")
                ax.plot(t, -k * sigma, color=colour, lw=0.9, ls=style)
        return typeset_unit(unit_label(f"{error}.{axes[0]}"))

    _each_panel(fig, draw)
    _legend(fig)
    return plt, fig


def plot_simulation(result: SimulationResult, path: Path | str, heading: str = "") -> Path:
    """Write :func:`simulation_figure` of ``result`` to the PNG file ``path``."""
    plt, fig = simulation_figure(result, heading)
    return _finish(plt, fig, path)


def sigma_comparison_figure(
    time: np.ndarray,
    sample: dict[str, np.ndarray],
    predicted: dict[str, np.ndarray],
    params: SinsParameters,
    heading: str = "",
    runs: int | None = None,
) -> tuple[Any, Any]:
    """(pyplot, figure): ensemble sample sigma (solid) vs predicted sigma (dashed) vs time [s].

    ``sample`` and ``predicted`` map ``'<quantity>.<axis>'`` (e.g. ``'attitude.north'``) to
    1-sigma values [SI] at ``time``. With ``runs``, the 99.9 % chi-square band of a sample
    sigma of that many runs is shaded around the prediction: the sample should stay in it.
    """
    from .montecarlo import variance_ratio_bounds

    band = tuple(math.sqrt(b) for b in variance_ratio_bounds(runs)) if runs and runs > 1 else None
    plt, fig = _layout(heading or "Monte Carlo: sample vs predicted 1-sigma", params)

    def draw(ax: Any, quantity: str, error: str, axes: tuple[str, ...]) -> str:
        shown = {
            axis: to_display(f"sigma.{quantity}.{axis}", predicted[f"{quantity}.{axis}"])
            for axis in axes
        }
        for axis in axes:
            name = f"sigma.{quantity}.{axis}"
            colour = COLOURS[axis]
            sampled = to_display(name, sample[f"{quantity}.{axis}"])
            ax.plot(time, sampled, color=colour, lw=1.2, label=f"{axis} sample")
            ax.plot(time, shown[axis], color=colour, lw=1.0, ls="--", label=f"{axis} predicted")
        if band is not None:
            label = f"99.9 % band of a {runs}-run sample"
            shared = _shared(list(shown.values()))
            for axis in axes[:1] if shared else axes:
                colour = ENVELOPE if shared else COLOURS[axis]
                lo, hi = band[0] * shown[axis], band[1] * shown[axis]
                ax.fill_between(time, lo, hi, color=colour, alpha=0.15, lw=0, label=label)
        return typeset_unit(unit_label(f"sigma.{quantity}.{axes[0]}"))

    _each_panel(fig, draw)
    _legend(fig)
    return plt, fig


def plot_sigma_comparison(
    time: np.ndarray,
    sample: dict[str, np.ndarray],
    predicted: dict[str, np.ndarray],
    params: SinsParameters,
    path: Path | str,
    heading: str = "",
    runs: int | None = None,
) -> Path:
    """Write :func:`sigma_comparison_figure` to the PNG file ``path``."""
    plt, fig = sigma_comparison_figure(time, sample, predicted, params, heading, runs)
    return _finish(plt, fig, path)


def comparison_figure(
    growths: dict[str, dict[str, np.ndarray]], heading: str = "", caption: str = ""
) -> tuple[Any, Any]:
    """(pyplot, figure): the 1-sigma growth of several IMUs on log-log axes.

    ``growths`` maps an IMU's label to :func:`sinsfmu.compare.growth` of it. Panels:
    attitude (tilt north solid, heading dashed) [deg], horizontal velocity RMS [m/s] and
    horizontal position DRMS [m], each IMU in its own colour, one legend.
    """
    plt = _pyplot()
    fig, panels = plt.subplots(1, 3, figsize=(15, 5.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (label, g) in enumerate(growths.items()):
        colour = colours[k % len(colours)]
        t = g["time"]
        panels[0].loglog(t, g["attitude.north"], color=colour, label=f"{label}")
        panels[0].loglog(t, g["attitude.down"], color=colour, ls="--")
        panels[1].loglog(t, g["velocity.horizontal"], color=colour)
        panels[2].loglog(t, g["position.horizontal"], color=colour)
    titles = (
        "attitude 1σ [deg]: tilt north (solid), heading (dashed)",
        "horizontal velocity RMS [m/s]",
        "horizontal position DRMS [m]",
    )
    for ax, title in zip(panels, titles, strict=True):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("time [s]")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(heading or "IMUs compared: 1-sigma growth", fontsize=11)
    if caption:
        fig.text(0.5, 0.01, caption, ha="center", va="bottom", fontsize=8)
    _legend(fig)
    return plt, fig


def plot_comparison(
    growths: dict[str, dict[str, np.ndarray]],
    path: Path | str,
    heading: str = "",
    caption: str = "",
) -> Path:
    """Write :func:`comparison_figure` to the PNG file ``path``."""
    plt, fig = comparison_figure(growths, heading, caption)
    fig.tight_layout(rect=(0.0, 0.05, 1.0, 0.9))
    fig.savefig(path, dpi=100, format="png")
    plt.close(fig)
    return Path(path)
