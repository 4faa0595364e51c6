"""Parameter cases whose sample paths are pinned to 0.1.0's (tests/test_pinned_paths.py).

Each case is start values, a list of communication steps [s] and the step indices at which
every output is recorded. The cases cover both modes, every vertical-channel option, every
sensor error source, initial errors and connected inputs, with steps long and short.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from fmu_driver import OUTPUT_NAMES, Instance

CASES: dict[str, dict[str, Any]] = {
    "schuler-every-source": {
        "start": {
            "seed": 11,
            "gyro.turn_on_bias_sigma": 4.8e-6,
            "gyro.markov_bias_sigma": 2.0e-6,
            "gyro.markov_bias_time": 300.0,
            "gyro.rate_random_walk": 1.0e-7,
            "gyro.bias.y": 1.0e-6,
            "accel.turn_on_bias_sigma": 2.0e-3,
            "accel.markov_bias_sigma": 5.0e-4,
            "accel.random_walk": 1.0e-5,
            "accel.bias.x": 3.0e-4,
            "init.attitude_error.north": 1.0e-4,
            "init.position_error.east": 5.0,
        },
        "steps": [0.01] * 400 + [1.0] * 200,
        "inputs": {},
    },
    "earth-rate-inertial-inputs": {
        "start": {
            "mode": 2,
            "vertical_channel": 1,
            "latitude": 0.7,
            "seed": 5,
            "gyro.markov_bias_sigma": 3.0e-6,
            "accel.markov_bias_sigma": 1.0e-3,
            "init.velocity_error.north": 0.1,
        },
        "steps": [0.1] * 300 + [5.0] * 100,
        "inputs": {"gyro.bias_input.z": 2.0e-6, "accel.noise_input.y": 1.0e-3},
    },
    "earth-rate-aided-noise-off": {
        "start": {
            "mode": 2,
            "vertical_channel": 2,
            "noise_enabled": False,
            "gyro.turn_on_bias_sigma": 1.0e-5,
            "gyro.bias.x": 2.0e-6,
            "gyro.bias.z": -1.0e-6,
            "accel.bias.y": 1.0e-3,
        },
        "steps": [0.25] * 400,
        "inputs": {},
    },
}


def record_indices(n_steps: int) -> list[int]:
    """The step indices (0-based, after the step) at which the outputs are pinned."""
    return sorted({0, 1, 2, 9, 99, n_steps // 3, n_steps // 2, n_steps - 2, n_steps - 1})


def run_case(fmu: Path | str, case: dict[str, Any]) -> dict[str, np.ndarray]:
    """Every output at :func:`record_indices` for one case, run through FMPy."""
    with Instance(fmu) as instance:
        instance.initialise(case["start"])
        instance.set(case["inputs"])
        rows = instance.run(case["steps"])
    picked = rows[record_indices(len(case["steps"]))]
    return {name: picked[:, i] for i, name in enumerate(OUTPUT_NAMES)}
