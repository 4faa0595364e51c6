"""The FMU's variable table: the one place that names, types, units and describes every
variable of the FMUs (DESIGN 4), in value-reference order.

Parameters come from the declarations in :mod:`sinsfmu.params` (default, unit, range, why);
inputs and outputs are declared here. The slave registers its variables from this table,
the modelDescriptions, the FMU documentation, the README's interface table and the C header
of the native core (:mod:`sinsfmu.codegen`) are generated from it. Output dependencies at
t = 0 (InitialUnknowns) are derived from the draw-order rule of :mod:`sinsfmu.sensors`.

The bias and noise inputs are one concept, an external sensor error held over each step:
both are added to the sensor's error (:data:`Variable.target`), and differ only in what a
user connects to them; the noise input's description says how to scale white noise.
"""

from __future__ import annotations

from dataclasses import dataclass

from .params import AXIS_WORDS, PARAMETER_SPECS
from .sensors import AXES, SENSORS, initial_draw_dependencies
from .stepper import OUTPUT_NAMES
from .truth import TRUTH_INPUTS, TRUTH_START
from .units import UNITS, DisplayUnit, Unit

__all__ = [
    "BY_NAME",
    "INPUTS",
    "OUTPUTS",
    "PARAMETERS",
    "UNITS",
    "VARIABLES",
    "DisplayUnit",
    "Unit",
    "Variable",
    "external_errors",
]


@dataclass(frozen=True)
class Variable:
    """One FMU variable.

    ``type`` is ``Real``, ``Integer`` or ``Boolean``; ``causality`` is ``parameter``,
    ``input`` or ``output``; ``start`` is None for outputs (initial = calculated).
    ``initial_dependencies`` lists, for an output, the variables its initial value depends
    on (ModelStructure/InitialUnknowns). ``why`` justifies a parameter's range. ``target``
    is, for a sensor error input, the index of the sensor error it adds to (gyro x y z =
    0 1 2, accel x y z = 3 4 5); ``truth_index`` for a ``truth.*`` input its place in the
    truth vector (:data:`sinsfmu.truth.TRUTH_INPUT_NAMES`).
    """

    name: str
    type: str
    causality: str
    variability: str
    description: str
    unit: str | None = None
    display_unit: str | None = None
    start: float | int | bool | None = None
    min: float | None = None
    max: float | None = None
    initial_dependencies: tuple[str, ...] = ()
    why: str = ""
    target: int = -1
    truth_index: int = -1


_SENSOR_UNITS = {"gyro": ("rad/s", "deg/h", "Gyro"), "accel": ("m/s2", "ug", "Accelerometer")}


def _parameters() -> list[Variable]:
    return [
        Variable(
            p.name,
            p.type,
            "parameter",
            "fixed",
            p.description,
            p.unit,
            p.display,
            p.start,
            p.low,
            p.high,
            why=p.why,
        )
        for p in PARAMETER_SPECS
    ]


def _inputs() -> list[Variable]:
    variables = []
    for k, sensor in enumerate(SENSORS):
        unit, display, word = _SENSOR_UNITS[sensor]
        for kind, text in (
            ("bias_input", "bias signal, held over each step"),
            ("noise_input", "noise signal, held over each step (sigma = density/sqrt(h))"),
        ):
            for axis, axis_name in enumerate(AXES):
                variables.append(
                    Variable(
                        f"{sensor}.{kind}.{axis_name}",
                        "Real",
                        "input",
                        "continuous",
                        f"{word} error input: {text}, axis {AXIS_WORDS[axis_name]} [{unit}]",
                        unit,
                        display,
                        0.0,
                        target=3 * k + axis,
                    )
                )
    for index, (truth, start) in enumerate(zip(TRUTH_INPUTS, TRUTH_START, strict=True)):
        variables.append(
            Variable(
                truth.name,
                "Real",
                "input",
                "continuous",
                truth.description + " (mode 3; start: at rest, level, north-facing)",
                truth.unit,
                truth.display,
                start,
                truth.low,
                truth.high,
                truth_index=index,
            )
        )
    return variables


def _output_info(name: str) -> tuple[str, str | None, str, tuple[str, ...]]:
    parts = name.split(".")
    deps: tuple[str, ...]
    if name == "sigma.position.horizontal":
        return (
            "m",
            None,
            "Predicted horizontal position error DRMS, sqrt(sigma north^2 + sigma east^2): the "
            "RMS of position_error.horizontal [m]",
            (),
        )
    if parts[0] == "sigma":
        unit, display = {
            "attitude": ("rad", "deg"),
            "velocity": ("m/s", None),
            "position": ("m", None),
        }[parts[1]]
        return unit, display, f"Predicted 1-sigma of the {parts[1]} error, {parts[2]} [{unit}]", ()
    if parts[1] == "total_error":
        sensor = parts[0]
        unit, display = ("rad/s", "deg/h") if sensor == "gyro" else ("m/s2", "ug")
        deps = (
            f"{sensor}.bias.{parts[2]}",
            f"{sensor}.bias_input.{parts[2]}",
            f"{sensor}.noise_input.{parts[2]}",
            *initial_draw_dependencies(sensor),
        )
        text = ("Gyro" if sensor == "gyro" else "Accelerometer") + (
            f" error now, axis {AXIS_WORDS[parts[2]]}: bias, inputs and bias states, "
            f"white noise excluded [{unit}]"
        )
        return unit, display, text, deps
    kind, axis = parts
    if name == "position_error.horizontal":
        return (
            "m",
            None,
            "Horizontal position error sqrt(north^2 + east^2) [m]",
            ("init.position_error.north", "init.position_error.east"),
        )
    if kind == "attitude_error":
        phi_axis = {"roll": "north", "pitch": "east", "heading": "down"}.get(axis, axis)
        text = (
            f"Attitude error phi, {axis} [rad]"
            if axis == phi_axis
            else f"{axis.capitalize()} error, computed minus true (= -phi {phi_axis}) [rad]"
        )
        deps = (f"init.attitude_error.{phi_axis}",)
        return "rad", "deg", text, deps
    unit = "m/s" if kind == "velocity_error" else "m"
    deps = (f"init.{kind}.{axis}",)
    if axis == "down":
        deps += ("vertical_channel",)
    return unit, None, f"{kind.replace('_', ' ').capitalize()}, {axis} [{unit}]", deps


def _outputs() -> list[Variable]:
    variables = []
    for name in OUTPUT_NAMES:
        unit, display, text, deps = _output_info(name)
        variables.append(
            Variable(
                name, "Real", "output", "continuous", text, unit, display, initial_dependencies=deps
            )
        )
    return variables


PARAMETERS: tuple[Variable, ...] = tuple(_parameters())
INPUTS: tuple[Variable, ...] = tuple(_inputs())
OUTPUTS: tuple[Variable, ...] = tuple(_outputs())
VARIABLES: tuple[Variable, ...] = PARAMETERS + INPUTS + OUTPUTS
"""Every variable, in value-reference order (value reference = index)."""
BY_NAME: dict[str, Variable] = {v.name: v for v in VARIABLES}


SENSOR_ERROR_INPUTS: tuple[Variable, ...] = tuple(v for v in INPUTS if v.target >= 0)
TRUTH_VARIABLES: tuple[Variable, ...] = tuple(v for v in INPUTS if v.truth_index >= 0)


def external_errors(inputs: list[float]) -> list[float]:
    """The six external sensor errors (gyro x y z [rad/s], accel x y z [m/s2]) from the
    input values in table order: each sensor error input adds to its
    :attr:`Variable.target`."""
    errors = [-0.0] * 6  # -0.0 + x == x for every x, so one input gives it unchanged
    for var, value in zip(INPUTS, inputs, strict=True):
        if var.target >= 0:
            errors[var.target] += value
    return errors


def truth_of(inputs: list[float]) -> list[float]:
    """The truth vector (mode 3) from the input values in table order."""
    truth = list(TRUTH_START)
    for var, value in zip(INPUTS, inputs, strict=True):
        if var.truth_index >= 0:
            truth[var.truth_index] = value
    return truth
