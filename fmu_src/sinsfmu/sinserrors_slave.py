"""pythonfmu slave of SinsErrors.fmu: a thin FMI face on :class:`sinsfmu.stepper.Stepper`.

pythonfmu loads this file by name from the FMU's ``resources/`` (the file name is unique to
this project: pythonfmu cannot load two FMUs whose scripts share one). The model package is
bundled next to it in ``resources/sinsfmu`` and loaded from there under a private module
name, so the FMU never picks up a different ``sinsfmu`` installed in the importer's Python.

Error handling. pythonfmu 0.7 turns an exception raised in a slave method into fmi2Fatal,
loses its text, and frees the Python instance on the spot; the importer's later
fmi2Terminate or fmi2FreeInstance then touches the freed object (measured: FMPy segfaults in
garbage collection, libcosim in fmi2Terminate). So no method here raises. Each failure is
logged (fmi2Error, category logStatusError) with a message naming the variable and its
allowed range, and reported through the one non-fatal failure status pythonfmu offers:
doStep returns False (fmi2Discard), leaving the model state unchanged.

- A bad parameter is logged when initialisation ends; exitInitializationMode still returns
  OK (libcosim 0.11 aborts its own process when it fails) and every doStep then fails with
  the same message.
- A NaN or infinite input, or a step size <= 0, fails that doStep.
- A malformed or foreign FMU state is logged and refused by setFMUstate; every doStep then
  fails until a good state is set.

pythonfmu 0.7 passes log messages to the importer only when logging is on, so each error is
also written to the process's stderr.
"""

from __future__ import annotations

import datetime
import importlib.util
import json
import math
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

_RUNTIME_NAME = "_sinserrors_fmu_runtime"
STATE_MAGIC = b"SinsErrors-FMUstate\n"
STATE_VERSION = 1
_REJECTED = "SinsErrors-rejected"


def _load_runtime(resources: str | None) -> ModuleType:
    """The ``sinsfmu`` package bundled in ``resources``, imported under a private name."""
    loaded = sys.modules.get(_RUNTIME_NAME)
    if loaded is not None:
        return loaded
    base = Path(resources) if resources else Path(__file__).resolve().parent
    package_dir = base / "sinsfmu"
    if not (package_dir / "__init__.py").is_file():  # running from the source tree
        package_dir = Path(__file__).resolve().parent
    spec = importlib.util.spec_from_file_location(
        _RUNTIME_NAME, package_dir / "__init__.py", submodule_search_locations=[str(package_dir)]
    )
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load the SinsErrors model package from {package_dir}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[_RUNTIME_NAME] = module
    spec.loader.exec_module(module)
    return module


def _submodule(name: str, resources: str | None) -> ModuleType:
    _load_runtime(resources)
    return importlib.import_module(f"{_RUNTIME_NAME}.{name}")


_CAUSALITY = {
    "parameter": Fmi2Causality.parameter,
    "input": Fmi2Causality.input,
    "output": Fmi2Causality.output,
}
_VARIABILITY = {"fixed": Fmi2Variability.fixed, "continuous": Fmi2Variability.continuous}
_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}


class SinsErrors(Fmi2Slave):
    """SINS error dynamics as an FMI 2.0 co-simulation slave."""

    author = "SinsErrors developers"
    license = "MIT"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if self.resources:  # see sinsfmu.pythonfmu_exit: a C host's exit must not abort
            binary = Path(self.resources).parent / "binaries" / "linux64" / "SinsErrors.so"
            _submodule("pythonfmu_exit", self.resources).hold_python_state(binary)
        self._variables = _submodule("variables", self.resources)
        self._params_mod = _submodule("params", self.resources)
        self._stepper_mod = _submodule("stepper", self.resources)
        self._md = _submodule("model_description", self.resources)
        self.modelName = self._md.MODEL_NAME
        self.description = self._md.DESCRIPTION
        self._values: dict[str, Any] = {v.name: v.start for v in self._variables.PARAMETERS}
        self._input_names = [v.name for v in self._variables.INPUTS]
        self._inputs = [0.0] * len(self._input_names)
        self._applied_inputs: list[float] | None = None  # what the stepper has now
        self._outputs = [0.0] * len(self._variables.OUTPUTS)
        self._stepper: Any = None
        self._init_error: str | None = None
        for var in self._variables.PARAMETERS:
            self._register(
                var,
                getter=self._param_getter(var.name),
                setter=self._param_setter(var.name, var.type),
            )
        for k, var in enumerate(self._variables.INPUTS):
            self._register(var, getter=self._input_getter(k), setter=self._input_setter(k))
        for k, var in enumerate(self._variables.OUTPUTS):
            self._register(var, getter=self._output_getter(k), setter=None)

    # -- variable plumbing ---------------------------------------------------------------
    def _register(self, var: Any, getter: Any, setter: Any) -> None:
        cls = _TYPES[var.type]
        kwargs: dict[str, Any] = {
            "causality": _CAUSALITY[var.causality],
            "variability": _VARIABILITY[var.variability],
            "description": var.description,
            "getter": getter,
            "setter": setter,
        }
        if var.start is not None:
            kwargs["start"] = var.start
        self.register_variable(cls(var.name, **kwargs), nested=False)

    def _param_getter(self, name: str) -> Any:
        return lambda: self._values[name]

    def _param_setter(self, name: str, kind: str) -> Any:
        convert = {"Real": float, "Integer": int, "Boolean": bool}[kind]

        def setter(value: Any) -> None:
            self._values[name] = convert(value)

        return setter

    def _input_getter(self, k: int) -> Any:
        return lambda: self._inputs[k]

    def _input_setter(self, k: int) -> Any:
        def setter(value: Any) -> None:
            self._inputs[k] = float(value)

        return setter

    def _output_getter(self, k: int) -> Any:
        return lambda: self._outputs[k]

    def _error(self, message: str) -> None:
        self.log(message, Fmi2Status.error, "logStatusError")
        # pythonfmu 0.7 forwards log messages only when the importer turned logging on
        # (FMPy: debug_logging=True); an error must reach the user either way.
        print(f"SinsErrors {self.instance_name}: error: {message}", file=sys.stderr, flush=True)

    # -- modelDescription ----------------------------------------------------------------
    def to_xml(self, model_options: dict[str, str] | None = None) -> Any:
        date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
        return self._md.build_model_description(f"{{{self.guid!s}}}", date)

    # -- life cycle ----------------------------------------------------------------------
    def exit_initialization_mode(self) -> None:
        self._init_error = None
        try:
            params = self._params_mod.SinsParameters.from_flat(self._values)
            self._stepper = self._stepper_mod.Stepper(params)
            self._apply_inputs()
            self._outputs = self._stepper.outputs().tolist()
        except Exception as exc:
            # Logged now, failed at the first doStep: libcosim 0.11 aborts its own process
            # when exitInitializationMode returns an error, and no importer may die of us.
            self._stepper = None
            self._init_error = f"invalid parameter: {exc}"
            self._error(f"exitInitializationMode: {self._init_error}; doStep will fail")

    def _apply_inputs(self) -> None:
        # Each input adds to its sensor error (the table's Variable.target).
        v = self._inputs
        if not math.isfinite(sum(v)):
            bad = next(k for k, value in enumerate(v) if not math.isfinite(value))
            raise ValueError(f"input {self._input_names[bad]} = {v[bad]!r}: inputs must be finite")
        self._stepper.set_external(self._variables.external_errors(v))
        self._applied_inputs = list(v)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            if self._stepper is None:
                raise RuntimeError(self._init_error or "doStep called before initialisation")
            if self._inputs != self._applied_inputs:
                self._apply_inputs()
            self._stepper.step(step_size)
            self._outputs = self._stepper.outputs().tolist()
            return True
        except Exception as exc:
            self._error(f"doStep at t = {current_time!r} s failed: {exc}")
            return False  # fmi2Discard; raising would free this instance (see module doc)

    # -- FMU state (pythonfmu saves only registered variables by default) ----------------
    def _get_fmu_state(self) -> dict[str, Any]:
        return {
            "format": "SinsErrors",
            "version": STATE_VERSION,
            "parameters": dict(self._values),
            "inputs": list(self._inputs),
            "stepper": None if self._stepper is None else self._stepper.get_state(),
        }

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        try:
            self._restore(state)
        except Exception as exc:
            # Not raised (see module doc): the instance refuses to step until a good state
            # is set or it is reset, so a rejected state can never pass unnoticed.
            self._stepper = None
            self._init_error = f"setFMUstate rejected the state: {exc}"
            self._error(f"setFMUstate: rejected state: {exc}; doStep will fail")

    def _restore(self, state: Any) -> None:
        if isinstance(state, dict) and state.get("format") == _REJECTED:
            raise ValueError(f"not a SinsErrors FMU state ({state.get('reason')})")
        if not isinstance(state, dict) or state.get("format") != "SinsErrors":
            raise ValueError("not a SinsErrors FMU state")
        if state.get("version") != STATE_VERSION:
            raise ValueError(f"unsupported state version {state.get('version')!r}")
        parameters = state.get("parameters")
        if not isinstance(parameters, dict) or set(parameters) != set(self._values):
            raise ValueError("state has a different parameter set")
        inputs = state.get("inputs")
        if (
            not isinstance(inputs, list)
            or len(inputs) != len(self._inputs)
            or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in inputs)
        ):
            raise ValueError("state has a different or malformed input set")
        stepper_state = state.get("stepper")
        stepper = None
        if stepper_state is not None:
            if self._stepper is not None and parameters == self._values:
                stepper = self._stepper  # same model: keep its discretisation cache
            else:
                params = self._params_mod.SinsParameters.from_flat(parameters)
                stepper = self._stepper_mod.Stepper(params)
            stepper.set_state(stepper_state)
        self._values = dict(parameters)
        self._inputs[:] = [float(x) for x in inputs]
        self._applied_inputs = None
        self._stepper = stepper
        self._init_error = None
        self._outputs = (
            stepper.outputs().tolist() if stepper is not None else [0.0] * len(self._outputs)
        )

    # pythonfmu calls the two (de)serializers on the class, not on the instance: they cannot
    # log. A blob that does not parse becomes a rejected-state marker, which
    # ``_set_fmu_state`` reports (logged, naming the reason) and refuses.
    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        """Serialized state: ``STATE_MAGIC`` then UTF-8 JSON (data only, never pickle)."""
        return STATE_MAGIC + json.dumps(state, allow_nan=False).encode("utf-8")

    @staticmethod
    def _fmu_state_from_bytes(data: bytes) -> dict[str, Any]:
        try:
            raw = bytes(data)
            if not raw.startswith(STATE_MAGIC):
                raise ValueError("missing SinsErrors state header")
            state = json.loads(raw[len(STATE_MAGIC) :].decode("utf-8"))
            if not isinstance(state, dict):
                raise ValueError("state is not a JSON object")
            return state
        except Exception as exc:
            return {"format": _REJECTED, "reason": f"{type(exc).__name__}: {exc}"}
