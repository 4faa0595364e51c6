"""Native SinsErrors FMU benchmarks, each ratio measured side by side in one run.

1. doStep of the native FMU through FMPy against a native do-nothing twin: the same FMI face
   (``fmi2_sinserrors.c``) linked with ``native/sins_core_null.c`` instead of the model core,
   driven identically (simulate_fmu, all outputs recorded, all twelve inputs applied at every
   step);
2. the raw C step (``native/bench_step.c``, no FMI) against the Python ``Stepper.step``,
   with every sensor error source active (the 27-state earth_rate model), and, for
   scale, with the defaults (9 states);
3. the whole paper scenario (180 s at 0.01 s, defaults) through FMPy: native FMU against
   the Python FMU.

Run: ``python benchmarks/bench_native.py [--steps N] [--repeats R]``. Not a test: times vary
with the machine; only the ratios mean something.
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
STEP = 0.01
ALL_SOURCES = {
    "mode": 2,
    "gyro.turn_on_bias_sigma": 2e-5,
    "gyro.markov_bias_sigma": 1e-5,
    "gyro.rate_random_walk": 1e-6,
    "accel.turn_on_bias_sigma": 1e-3,
    "accel.markov_bias_sigma": 5e-4,
    "accel.random_walk": 1e-5,
}


def unpack(fmu: Path, dest: Path) -> Path:
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(dest)
    return dest


def build_fmus(tmp: Path) -> dict[str, Path]:
    """Unpacked native FMU, its do-nothing twin and the Python FMU."""
    from sinsfmu.build import build_fmu
    from sinsfmu.native_build import (
        FMI2_SOURCES,
        NATIVE_DIR,
        build_fmi2_fmu,
        compile_shared,
        fmi_headers,
    )

    native_fmu = build_fmi2_fmu(tmp / "SinsErrors-fmi2.fmu")
    native = unpack(native_fmu, tmp / "native")
    twin = unpack(native_fmu, tmp / "twin")
    sources = [
        HERE / "native" / "sins_core_null.c" if n == "sins_core.c" else NATIVE_DIR / n
        for n in FMI2_SOURCES
    ]
    compile_shared(
        sources, twin / "binaries" / "linux64" / "SinsErrors.so", [NATIVE_DIR, fmi_headers()]
    )
    python = unpack(build_fmu(tmp / "SinsErrors.fmu"), tmp / "python")
    return {"native": native, "twin": twin, "python": python}


def time_fmpy(fmu: Path, steps: int, start: dict[str, object] | None = None) -> float:
    """Seconds for simulate_fmu over ``steps`` steps of 0.01 s, inputs applied every step."""
    from fmpy import simulate_fmu

    from sinsfmu.variables import INPUTS

    # every input connected (a constant 1e-6 on each), as a master with wired inputs does
    names = [v.name for v in INPUTS]
    inputs = np.array(
        [(0.0, *[1e-6] * len(names)), (steps * STEP, *[1e-6] * len(names))],
        dtype=[("time", float)] + [(n, float) for n in names],
    )
    begin = time.perf_counter()
    simulate_fmu(
        str(fmu),
        stop_time=steps * STEP,
        output_interval=STEP,
        input=inputs,
        start_values=start or {},
        validate=False,
    )
    return time.perf_counter() - begin


def time_c_step(tmp: Path, steps: int, repeats: int, config: str) -> float:
    """Nanoseconds per raw C step, from native/bench_step.c compiled as the FMU is;
    ``config`` is ``all`` (every source) or ``defaults``."""
    from sinsfmu.native_build import CORE_SOURCES, NATIVE_DIR, OPTIMISATION, compiler

    exe = tmp / "bench_step"
    subprocess.run(
        [
            compiler(),
            "-std=c99",
            *OPTIMISATION,
            f"-I{NATIVE_DIR}",
            "-o",
            str(exe),
            str(HERE / "native" / "bench_step.c"),
            *(str(NATIVE_DIR / n) for n in CORE_SOURCES),
            "-lm",
        ],
        check=True,
    )
    out = subprocess.run(
        [str(exe), str(steps), str(repeats), config], check=True, capture_output=True, text=True
    ).stdout
    print(f"  C core:           {out.strip()}")
    return float(out.split(":")[1].split("ns/step")[0])


def time_python_step(steps: int, repeats: int, config: str) -> float:
    """Nanoseconds per Python Stepper.step with the parameters of ``config``."""
    from sinsfmu.params import SinsParameters
    from sinsfmu.stepper import Stepper

    best = float("inf")
    for _ in range(repeats):
        stepper = Stepper(SinsParameters.from_flat(ALL_SOURCES if config == "all" else {}))
        stepper.step(STEP)  # discretise outside the timed loop
        begin = time.perf_counter()
        for _ in range(steps):
            stepper.step(STEP)
        best = min(best, time.perf_counter() - begin)
    print(f"  Python Stepper:   {stepper.n_states} states: {best / steps * 1e9:.1f} ns/step")
    return best / steps * 1e9


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=18000, help="steps of 0.01 s (180 s)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        fmus = build_fmus(tmp)
        best = {name: float("inf") for name in fmus}
        for _ in range(args.repeats):  # interleaved, best of N
            for name, fmu in fmus.items():
                best[name] = min(best[name], time_fmpy(fmu, args.steps))
        per = {name: value / args.steps * 1e6 for name, value in best.items()}
        print(f"1. FMPy simulate_fmu, {args.steps} steps of {STEP} s, all outputs recorded")
        print(f"  native FMU        {per['native']:7.2f} us/step")
        print(f"  do-nothing twin   {per['twin']:7.2f} us/step")
        print(f"  ratio             {per['native'] / per['twin']:7.2f} (target <= 1.2)")
        for config, label in (("all", "every sensor source active"), ("defaults", "defaults")):
            print(f"2. one step, {label}, {args.steps} steps")
            c_ns = time_c_step(tmp, args.steps, args.repeats, config)
            py_ns = time_python_step(args.steps, args.repeats, config)
            print(f"  ratio Python / C  {py_ns / c_ns:7.2f} (target >= 20 with every source)")
        print("3. paper scenario (defaults, 180 s at 0.01 s) through FMPy")
        print(f"  native FMU        {best['native']:7.3f} s")
        print(f"  Python FMU        {best['python']:7.3f} s")
        print(f"  ratio Python / native {best['python'] / best['native']:5.2f}")


if __name__ == "__main__":
    main()
