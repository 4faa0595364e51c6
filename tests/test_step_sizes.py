"""Step sizes the master computes: a restored run continues bit for bit, and the Python and
native FMUs discretise every step alike, for any step size.

The step size is rounded by ``discretize.canonical_step`` (and ``sins_canonical_step`` in
C), a function of the step size alone; before, the rounding depended on the time at which
a step size was first seen (kept in a memo that the FMU state did not hold, and that the
native FMU's 16-slot table could evict), so a restored run with h = 1/3 s differed by
1.4e-11 of the range, and two step sizes sharing a slot of that table by 2.3e-10.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from fmu_driver import Instance

START = {
    "mode": 2,
    "seed": 3,
    "gyro.turn_on_bias_sigma": 2e-5,
    "gyro.markov_bias_sigma": 1e-5,
    "gyro.rate_random_walk": 1e-6,
    "accel.turn_on_bias_sigma": 1e-3,
    "accel.random_walk": 1e-5,
    "init.velocity_error.north": 0.1,
}
THIRD = 1.0 / 3.0


def _jittered(nominal: float, first: int, count: int) -> list[float]:
    """A master's steps (k+1) h - k h from step ``first`` on: the same nominal step, with
    different last bits."""
    points = np.arange(first, first + count + 1) * nominal
    return np.diff(points).tolist()


def _memo_slot(h: float) -> int:
    """The slot of h in the native FMU's step-size memo (sins_core.c rounded_step)."""
    (bits,) = struct.unpack("<Q", struct.pack("<d", h))
    return (bits ^ (bits >> 17) ^ (bits >> 31)) % 16


def _colliding_pair() -> tuple[float, float]:
    """Two non-decimal step sizes that share a slot of the native memo."""
    for k in range(7, 200):
        other = 1.0 / k
        if _memo_slot(other) == _memo_slot(THIRD) and round(other, 9) != other:
            return THIRD, other
    raise AssertionError("no colliding step size found")


def _restored_run(fmu: Path, before: list[float], after: list[float]) -> None:
    """A run saved after ``before`` and continued over ``after`` in a fresh instance gives
    the outputs of the uninterrupted run, bit for bit."""
    with Instance(fmu) as inst:
        inst.initialise(START)
        inst.run(before)
        state = inst.slave.getFMUstate()
        blob = inst.slave.serializeFMUstate(state)
        inst.slave.freeFMUstate(state)
        expected = inst.run(after)
    with Instance(fmu) as fresh:
        fresh.initialise(START)
        restored = fresh.slave.deSerializeFMUstate(blob)
        fresh.slave.setFMUstate(restored)
        fresh.slave.freeFMUstate(restored)
        fresh.time = sum(before)
        got = fresh.run(after)
    np.testing.assert_array_equal(got, expected)


STEP_PATTERNS = {
    "third": ([THIRD] * 150, [THIRD] * 300),
    "jittered-third": (_jittered(THIRD, 0, 150), _jittered(THIRD, 150, 300)),
    "colliding": (
        [_colliding_pair()[0]] * 20 + [_colliding_pair()[1]] * 20,
        ([_colliding_pair()[0]] * 140 + [_colliding_pair()[1]] * 140) * 2,
    ),
}


@pytest.mark.parametrize("pattern", list(STEP_PATTERNS))
def test_native_run_restored_in_a_fresh_instance_continues_bit_for_bit(
    native_fmi2_path: Path, pattern: str
) -> None:
    _restored_run(native_fmi2_path, *STEP_PATTERNS[pattern])


@pytest.mark.parametrize("pattern", ["third", "colliding"])
def test_python_run_restored_in_a_fresh_instance_continues_bit_for_bit(
    fmu_path: Path, pattern: str
) -> None:
    before, after = STEP_PATTERNS[pattern]
    _restored_run(fmu_path, before, after[:150])


def test_colliding_step_sizes_are_discretised_alike_in_python_and_c(
    fmu_path: Path, native_fmi2_path: Path
) -> None:
    """Two step sizes sharing the native memo's slot, each long enough for native blocks
    (128 steps), taking turns: the deterministic outputs agree across implementations."""
    first, second = _colliding_pair()
    steps = ([first] * 140 + [second] * 140 + [first, second] * 10) * 2
    start = {**START, "noise_enabled": False}
    runs = []
    for fmu in (fmu_path, native_fmi2_path):
        with Instance(fmu) as inst:
            inst.initialise(start)
            runs.append(inst.run(steps))
    python, native = runs
    scale = np.abs(python).max(axis=0)
    scale[scale == 0.0] = 1.0
    worst = float((np.abs(native - python) / scale).max())
    assert worst < 1e-12, f"native differs from Python by {worst:.3g} of the range"
