"""The native per-step kernels (``fmu_src/native/sins_kernels.c``) on their own.

Every instruction-set version this CPU runs (the x86-64-v4 and -v3 builds and the baseline
are forced in turn) gives the same run as the baseline; the normal stream is the Python
FMU's (``philox.NormalBuffer``) for every version; Philox4x64-10 blocks are bit-identical
to ``philox.philox4x64_10`` (itself tested against numpy.random); and the Box-Muller
log, cos and sin are within an ulp or two of the exact values (mpmath as the oracle). The
sources also build warning-free with clang (zig's, from PyPI), which compiles the portable
version only, and give the same run.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

from sinsfmu.native_build import CORE_SOURCES, NATIVE_DIR, OPTIMISATION, compiler
from sinsfmu.philox import NormalBuffer, philox4x64_10

KERNEL_CHECK = Path(__file__).resolve().parent / "native" / "kernel_check.c"
BASELINE = 0


def _compile(cc: list[str], exe: Path) -> Path:
    """kernel_check.c linked with the core, compiled as the FMU is, warnings as errors."""
    command = [*cc, "-std=c99", *OPTIMISATION, "-Wall", "-Wextra", "-Werror"]
    sources = [str(NATIVE_DIR / n) for n in CORE_SOURCES]
    subprocess.run(
        [*command, f"-I{NATIVE_DIR}", "-o", str(exe), str(KERNEL_CHECK), *sources, "-lm"],
        check=True,
    )
    return exe


@pytest.fixture(scope="module")
def kernel_check(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _compile([compiler()], tmp_path_factory.mktemp("kernels") / "kernel_check")


def _numbers(exe: Path, *args: object) -> np.ndarray:
    run = subprocess.run(
        [str(exe), *(str(a) for a in args)], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 0, run.stderr
    return np.array([float(x) for x in run.stdout.split()])


@pytest.fixture(scope="module")
def isas(kernel_check: Path) -> list[int]:
    found = [int(x) for x in _numbers(kernel_check, "isas")]
    assert BASELINE in found
    return found


@pytest.mark.parametrize("config", ["all", "defaults"])
def test_every_instruction_set_gives_the_baseline_run(
    kernel_check: Path, isas: list[int], config: str
) -> None:
    """Paths and sigmas over 2000 steps (blocks, one-off steps, new blocks): the versions
    differ in fused multiply-adds and summation order only."""
    baseline = _numbers(kernel_check, "run", BASELINE, config, 2000).reshape(-1, 28)
    assert np.isfinite(baseline).all() and np.abs(baseline[:, 19:]).max() > 0
    scale = np.abs(baseline).max(axis=0) + 1e-300
    for isa in isas:
        other = _numbers(kernel_check, "run", isa, config, 2000).reshape(-1, 28)
        worst = float((np.abs(other - baseline) / scale).max())
        assert worst < 1e-12, f"instruction set {isa}: {worst:.3g} of the output's range"


def test_clang_builds_the_sources_and_gives_the_same_run(
    kernel_check: Path, tmp_path: Path
) -> None:
    clang = [sys.executable, "-m", "ziglang", "cc"]
    exe = _compile(clang, tmp_path / "kernel_check_clang")
    assert [int(x) for x in _numbers(exe, "isas")] == [BASELINE]  # GCC-only multiversioning
    expected = _numbers(kernel_check, "run", BASELINE, "all", 2000).reshape(-1, 28)
    got = _numbers(exe, "run", BASELINE, "all", 2000).reshape(-1, 28)
    scale = np.abs(expected).max(axis=0) + 1e-300
    assert float((np.abs(got - expected) / scale).max()) < 1e-12


@pytest.mark.parametrize(("seed", "position"), [(7, 0), (12345, 1_000_001), (2**31 - 1, 3)])
def test_normals_are_the_python_stream_for_every_instruction_set(
    kernel_check: Path, isas: list[int], seed: int, position: int
) -> None:
    buffer = NormalBuffer(seed)
    buffer.position = position
    expected = buffer.take(301)
    for isa in isas:
        got = _numbers(kernel_check, "normals", isa, seed, position, 301)
        # numpy's vectorised log/cos/sin and ours may differ in the last bits
        np.testing.assert_allclose(got, expected, rtol=0, atol=4e-15, err_msg=f"isa {isa}")


def test_philox_blocks_are_bit_identical_to_the_python_block_function(
    kernel_check: Path,
) -> None:
    rng = np.random.default_rng(3)
    mask = np.uint64(2**64 - 1)
    counters = rng.integers(0, mask, size=(20, 4), dtype=np.uint64, endpoint=True)
    counters[0] = 0
    counters[1] = mask
    for key in [(0, 0), (12345, 0), (2**64 - 1, 2**64 - 1)]:
        expected = philox4x64_10(counters, key)
        for counter, words in zip(counters, expected, strict=True):
            run = subprocess.run(
                [str(kernel_check), "philox", *map(str, key), *(str(int(c)) for c in counter)],
                capture_output=True,
                text=True,
                check=True,
            )
            assert [int(x) for x in run.stdout.split()] == [int(w) for w in words]


def _integers() -> list[int]:
    """u = m 2^-53: random m, the ends, the log's sqrt(2) split, the quarter turns."""
    rng = np.random.default_rng(11)
    picks = [int(m) for m in rng.integers(1, 2**53, size=600, endpoint=True)]
    shifts = rng.integers(1, 52, 200)  # small u too
    picks += [int(m) >> int(s) or 1 for m, s in zip(picks[:200], shifts, strict=True)]
    edges = [1, 2, 3, 2**52 - 1, 2**52, 2**52 + 1, 2**53 - 1, 2**53]
    root2 = int(2**52 * 1.4142135623730951)  # mantissas either side of the split
    edges += [root2 - 1, root2, root2 + 1, root2 + 2]
    for q in range(1, 5):  # quarter turns and the eighths where the rounding of q flips
        for centre in (q * 2**51, q * 2**51 - 2**50):
            edges += [centre - 1, centre, centre + 1]
    return [m for m in picks + edges if 1 <= m <= 2**53]


def test_log_cos_sin_are_accurate_to_an_ulp_or_two(kernel_check: Path) -> None:
    ms = _integers()
    got = np.concatenate(
        [
            _numbers(kernel_check, "elementary", *ms[i : i + 200]).reshape(-1, 3)
            for i in range(0, len(ms), 200)
        ]
    )
    mpmath.mp.prec = 120
    worst_log = worst_trig = 0.0
    for m, (log_u, cos_u, sin_u) in zip(ms, got, strict=True):
        u = mpmath.mpf(m) / 2**53  # exact at 120 bits
        exact_log = mpmath.log(u)
        angle = 2 * mpmath.pi * u
        worst_log = max(worst_log, abs(float((log_u - exact_log) / max(abs(exact_log), 1))))
        worst_trig = max(
            worst_trig,
            abs(float(cos_u - mpmath.cos(angle))),
            abs(float(sin_u - mpmath.sin(angle))),
        )
    assert worst_log < 3.4e-16, worst_log  # 1.5 ulp of |log u| (or of 1, near u = 1)
    assert worst_trig < 3.4e-16, worst_trig  # ~1.5 ulp of 1
