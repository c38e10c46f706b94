"""Parameter files: TOML <-> VehicleParameters, Seat and PassengerParameters.

One file per kind (:data:`KINDS`): ``vehicle`` (:class:`~ridecomfort_mj.vehicle.VehicleParameters`,
Table 13), ``seat`` (:class:`~ridecomfort_mj.passenger.parameters.Seat`, Tables 5 and 9 and
the backrest angle) and ``passenger`` (the choices of
:class:`~ridecomfort_mj.passenger.parameters.PassengerParameters`: stiffness set, muscle
rest length, gravity). :func:`template` writes a complete file, every field with its unit,
default, allowed range and source (``ridecomfort params show KIND``); :func:`load_file`
reads one back.

File format
-----------
A flat TOML table, one key per field (a line left out keeps its default)::

    kind = "vehicle"          # optional; when present it must match the file's use
    total_mass = 1500.0       # a number: in the field's SI unit (the template names it)
    wheelbase = "2700 mm"     # or a string "<number> <unit>" in one of the units allowed

An unknown key, a value of the wrong type, a unit not allowed for the field or a value
outside the field's range raises :class:`~ridecomfort_mj.errors.ParameterError` naming the
file, the field, the value and what is allowed.

This module sits above ``vehicle/`` and ``passenger/`` in the layer order (it builds their
dataclasses), beside ``scene``; it was ``ridecomfort_mj.io.params``, which re-exports it
for one release.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ridecomfort_mj import __version__
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.io import inputs
from ridecomfort_mj.io.atomic import atomic_write_bytes, params_dict
from ridecomfort_mj.passenger.parameters import (
    DEFAULT_PRESET,
    LEGACY_PRESET,
    LUMBAR_ACTUATIONS,
    PASSENGER_PRESETS,
    STEP_RULES,
    PassengerParameters,
    Seat,
    StepRule,
    passenger_preset,
    preset_name,
)
from ridecomfort_mj.provenance import check_value, param_fields, provenance, provenance_table
from ridecomfort_mj.settings import setting
from ridecomfort_mj.vehicle.parameters import VehicleParameters

KINDS: dict[str, type] = {
    "vehicle": VehicleParameters,
    "seat": Seat,
    "passenger": PassengerParameters,
}
"""Parameter-file kinds and the dataclass each one fills."""

_DEG = math.pi / 180.0

#: For each SI unit a field may have, the units a file may write it in: factor to SI.
UNITS: dict[str, dict[str, float]] = {
    "kg": {"kg": 1.0, "g": 1e-3, "t": 1e3},
    "m": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "m/s^2": {"m/s^2": 1.0},
    "kg m^2": {"kg m^2": 1.0, "kg cm^2": 1e-4},
    "Hz": {"Hz": 1.0, "rad/s": 1.0 / (2.0 * math.pi)},
    "N m/deg": {"N m/deg": 1.0, "N m/rad": _DEG, "kN m/deg": 1e3},
    "N": {"N": 1.0, "kN": 1e3},
    "N/rad": {"N/rad": 1.0, "kN/rad": 1e3, "N/deg": 1.0 / _DEG},
    "N/m": {"N/m": 1.0, "kN/m": 1e3, "N/mm": 1e3},
    "N s/m": {"N s/m": 1.0, "kN s/m": 1e3},
    "rad": {"rad": 1.0, "deg": _DEG},
    "-": {"-": 1.0, "%": 1e-2},
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def _norm(unit: str) -> str:
    return re.sub(r"[\s·*]", "", unit)


def _kind_class(kind: str) -> type:
    if kind not in KINDS:
        raise ParameterError(f"unknown parameter kind {kind!r}; allowed: {', '.join(KINDS)}")
    return KINDS[kind]


def _file_fields(kind: str) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in param_fields(_kind_class(kind))}


def to_si(value: Any, field: dataclasses.Field, *, where: str = "") -> Any:
    """`value` of a file (a number in SI, or ``"<number> <unit>"``) in the field's SI unit.

    Raises ParameterError naming the field for a bad type or a unit not allowed.

    Parameters
    ----------
    value : float, int or str
        A number (already in the field's SI unit) or ``"<number> <unit>"`` with a unit of
        :data:`UNITS` for the field's SI unit; a string for a field with choices.
    field : dataclasses.Field
        A parameter field (its metadata name its SI ``unit``).
    where : str
        Prefix of the error message (the file).

    Returns
    -------
    float or str
        The value in the field's SI unit (the choice, for a field with choices).

    Raises
    ------
    ParameterError
        A boolean, a malformed string or a unit not allowed for the field.

    Examples
    --------
    >>> import dataclasses
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> wheelbase = {f.name: f for f in dataclasses.fields(VehicleParameters)}["wheelbase"]
    >>> to_si("2700 mm", wheelbase), to_si(2.7, wheelbase)
    (2.7, 2.7)
    """
    name = f"{where}{field.name}"
    unit = field.metadata["unit"]
    if field.metadata.get("choices"):
        if not isinstance(value, str):
            raise ParameterError(
                f"{name} = {value!r}: must be one of {', '.join(field.metadata['choices'])}"
            )
        return value
    if isinstance(value, bool):
        raise ParameterError(f"{name} = {value!r}: must be a number in {unit}")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        m = _QUANTITY.match(value)
        if not m:
            raise ParameterError(
                f"{name} = {value!r}: must be a number in {unit} or a string "
                f"'<number> <unit>' with unit one of {', '.join(UNITS[unit])}"
            )
        number, u = float(m.group(1)), m.group(2) or unit
        factors = {_norm(k): v for k, v in UNITS[unit].items()}
        if _norm(u) not in factors:
            raise ParameterError(
                f"{name} = {value!r}: unit {u!r} is not allowed for this field; "
                f"allowed units: {', '.join(UNITS[unit])}"
            )
        return number * factors[_norm(u)]
    raise ParameterError(f"{name} = {value!r}: must be a number in {unit}")


def apply_values(base, values: Mapping[str, Any], *, where: str = ""):
    """A copy of parameter dataclass `base` with `values` (file values, see :func:`to_si`).

    Every key must be a field of `base`'s class; each value is converted to SI and checked
    against the field's range. Raises ParameterError naming the field.

    Parameters
    ----------
    base : dataclass instance
        VehicleParameters, Seat or PassengerParameters.
    values : mapping of str to value
        Field name to a file value (see :func:`to_si`).
    where : str
        Prefix of the error messages (the file).

    Returns
    -------
    dataclass instance
        A copy of `base` with the values in SI.

    Raises
    ------
    ParameterError
        An unknown field (with the nearest name), a bad value or unit, or a value out of
        the field's range.

    Examples
    --------
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> apply_values(VehicleParameters(), {"total_mass": "1.5 t"}).total_mass  # [kg]
    1500.0
    >>> apply_values(VehicleParameters(), {"total_mas": 1500})
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: unknown field 'total_mas' (did you mean 'total_mass'?)...
    """
    fields = {f.name: f for f in param_fields(base)}
    changes = {}
    for key, raw in values.items():
        if key not in fields:
            near = difflib.get_close_matches(key, fields, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ParameterError(
                f"{where}unknown field {key!r}{hint}; allowed fields: {', '.join(fields)}"
            )
        v = to_si(raw, fields[key], where=where)
        check_value(fields[key], v, where=where)
        changes[key] = v
    try:
        return dataclasses.replace(base, **changes)
    except ParameterError as exc:
        raise ParameterError(f"{where}{exc}") from None


def read_toml(path: str | os.PathLike) -> dict:
    """The TOML table of `path`; ParameterError for a missing or malformed file."""
    p = Path(path)
    text = inputs.read_text(p, "parameter file", inputs.MAX_SMALL_FILE_BYTES, bom=False)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{p}: not a valid TOML file ({exc})") from None


def load_file(path: str | os.PathLike, kind: str, base=None):
    """Read a ``kind`` parameter file into its dataclass (fields left out keep `base`'s values).

    Parameters
    ----------
    path : path-like
        A TOML file as written by :func:`template`.
    kind : {"vehicle", "seat", "passenger"}
    base : dataclass instance, optional
        The values of fields the file leaves out (default: the class defaults).
    """
    cls = _kind_class(kind)
    table = read_toml(path)
    where = f"{path}: "
    declared = table.pop("kind", kind)
    if declared != kind:
        raise ParameterError(
            f"{where}kind = {declared!r}, but a {kind!r} file was expected "
            f"(use it with {OPTION_OF_KIND.get(declared, '--' + declared)} FILE)"
            if declared in KINDS
            else f"{where}kind = {declared!r}: allowed are {', '.join(KINDS)}"
        )
    nested = [k for k, v in table.items() if isinstance(v, dict)]
    if nested:
        raise ParameterError(
            f"{where}[{nested[0]}]: a {kind} file is one flat table of fields "
            f"(no sections); allowed fields: {', '.join(_file_fields(kind))}"
        )
    return apply_values(base if base is not None else cls(), table, where=where)


def load_vehicle_file(path: str | os.PathLike) -> VehicleParameters:
    """A :class:`VehicleParameters` from a ``vehicle`` TOML file."""
    return load_file(path, "vehicle")


def load_seat_file(path: str | os.PathLike) -> Seat:
    """A :class:`Seat` from a ``seat`` TOML file."""
    return load_file(path, "seat")


def load_passenger_file(path: str | os.PathLike, seat: Seat | None = None) -> PassengerParameters:
    """A :class:`PassengerParameters` from a ``passenger`` TOML file, with `seat` (default
    Seat())."""
    base = PassengerParameters() if seat is None else PassengerParameters(seat=seat)
    return load_file(path, "passenger", base)


def _toml_value(v: Any) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


#: The command-line option that reads a parameter file of each kind.
OPTION_OF_KIND = {"vehicle": "--vehicle", "seat": "--seat-params", "passenger": "--passenger"}


def template(kind: str, values=None) -> str:
    """A complete ``kind`` TOML file: every field with its unit, default, range and source.

    `values` (an instance of the kind's dataclass, default the defaults) gives the values
    written; the comments always name the default. :func:`load_file` reads it back to an
    equal object.

    Parameters
    ----------
    kind : {"vehicle", "seat", "passenger"}
        The file's kind.
    values : dataclass instance, optional
        The values written (SI; default the class defaults).

    Returns
    -------
    str
        The TOML text.

    Raises
    ------
    ParameterError
        An unknown kind.

    Examples
    --------
    The round trip gives back an equal object (values in SI, the 20 deg backrest in rad):

    >>> import math, tempfile
    >>> from pathlib import Path
    >>> from ridecomfort_mj.passenger.parameters import Seat
    >>> seat = apply_values(Seat(), {"cushion_stiffness": "60 kN/m", "backrest_angle": "20 deg"})
    >>> seat.cushion_stiffness, math.isclose(seat.backrest_angle, math.radians(20))
    (60000.0, True)
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "seat.toml").write_text(template("seat", seat))
    >>> load_file(folder / "seat.toml", "seat") == seat
    True
    >>> import shutil
    >>> shutil.rmtree(folder)
    """
    cls = _kind_class(kind)
    obj = cls() if values is None else values
    lines = [
        f"# ridecomfort_mj {kind} parameters ({cls.__name__}), SI units.",
        f"# Written by `ridecomfort params show {kind}` (ridecomfort_mj {__version__}).",
        '# A value is a number in the unit named above it, or a string "<number> <unit>" in',
        '# one of the units listed (e.g. "1.5 t", "20 deg"). A line left out keeps its default.',
        f"# Use it with {OPTION_OF_KIND[kind]} FILE.",
        f'kind = "{kind}"',
        "",
    ]
    for info in provenance(obj):
        unit = info.unit
        alt = [u for u in UNITS.get(unit, {}) if u != unit]
        lines.append(f"# {info.source}")
        if isinstance(info.default, str):
            lines.append(f"# allowed: one of {info.allowed}; default {_toml_value(info.default)}")
        else:
            allowed = info.allowed
            if unit == "rad":
                lo, hi = (float(v) / _DEG for v in allowed[1:-1].split(","))
                allowed += f" rad = {allowed[0]}{lo:g}, {hi:g}{allowed[-1]} deg"
            lines.append(
                f"# unit {unit}"
                + (f" (or {', '.join(alt)})" if alt else "")
                + f"; allowed {allowed}; default {_toml_value(info.default)}"
            )
        lines.append(f"{info.name} = {_toml_value(info.value)}")
        lines.append("")
    return "\n".join(lines)


def as_record(obj) -> dict:
    """``{field: {"value", "unit", "source"}}`` of a parameter dataclass (for result files).

    Parameters
    ----------
    obj : dataclass instance
        VehicleParameters, Seat or PassengerParameters.

    Returns
    -------
    dict
        Per field its value (SI), SI unit and source (a table of the spec, or "assumed").

    Examples
    --------
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> r = as_record(VehicleParameters(total_mass=1500.0))["total_mass"]
    >>> r["value"], r["unit"]
    (1500.0, 'kg')
    """
    return {i.name: {"value": i.value, "unit": i.unit, "source": i.source} for i in provenance(obj)}


#: Where a result folder keeps copies of the parameter files it ran with.
PARAMETERS_DIR = "parameters"


def parameter_record(sources: Mapping[str, Any], used: Mapping[str, Any]) -> dict:
    """The ``parameter_files`` record of a result JSON: per kind (vehicle, seat, passenger)
    the file it came from (``sources``, None: none), its copy in the result folder and, for
    the kinds in `used`, every field's value, unit and source (:func:`as_record`).

    Parameters
    ----------
    sources : mapping of str to path or None
        The parameter file of each kind given (``vehicle``, ``seat``, ``passenger``).
    used : mapping of str to dataclass instance
        The parameters each kind ran with.

    Returns
    -------
    dict
        Per kind: ``file`` and ``copy`` (``parameters/<kind>.toml``; None without a file)
        and, for the kinds used, ``values`` (:func:`as_record`).

    Examples
    --------
    >>> from ridecomfort_mj.vehicle.parameters import VehicleParameters
    >>> rec = parameter_record({"vehicle": "my_car.toml"}, {"vehicle": VehicleParameters()})
    >>> rec["vehicle"]["copy"], rec["seat"], rec["vehicle"]["values"]["total_mass"]["unit"]
    ('parameters/vehicle.toml', {'file': None, 'copy': None}, 'kg')
    """
    record = {}
    for kind in ("vehicle", "seat", "passenger"):
        path = sources.get(kind)
        entry: dict[str, Any] = {"file": None, "copy": None}
        if path is not None:
            entry = {"file": str(path), "copy": f"{PARAMETERS_DIR}/{kind}.toml"}
        if kind in used:
            entry["values"] = as_record(used[kind])
        record[kind] = entry
    return record


def copy_parameter_files(sources: Mapping[str, Any], folder: Path) -> list[Path]:
    """Copy the parameter files of `sources` into ``folder/parameters/<kind>.toml``."""
    written = []
    for kind, path in sources.items():
        if path is not None:
            dest = Path(folder) / PARAMETERS_DIR / f"{kind}.toml"
            written.append(atomic_write_bytes(dest, Path(path).read_bytes()))
    return written


def is_parameter_file(value) -> bool:
    """True if `value` names a file rather than a preset (a .toml name or an existing path)."""
    text = str(value)
    return text.lower().endswith(".toml") or Path(text).is_file()


@dataclasses.dataclass(frozen=True)
class ParameterChoice:
    """Which vehicle, seat and passenger a run uses: presets, parameter files and the seat
    adjustments, as a command's options give them (each field is the option of its name).

    A command offers the fields it needs (``simulate`` all of them, ``evaluate`` the
    passenger and the seat file, ``study control`` no seat file).

    Examples
    --------
    >>> choice = ParameterChoice(lumbar_preload=60.0)
    >>> p = choice.passenger_parameters()
    >>> p.seat.backrest_lumbar_preload, choice.passenger_spec() == p
    (60.0, True)
    >>> ParameterChoice().passenger_spec() == DEFAULT_PRESET
    True
    """

    passenger: str | None = setting(
        DEFAULT_PRESET,
        metavar="PRESET|FILE",
        doc=f"passenger preset ({', '.join(PASSENGER_PRESETS)}; {LEGACY_PRESET} reproduces "
        f"results made before the presets existed; docs/passenger.md, 'Presets') or a "
        f"passenger parameter file (.toml; template: `ridecomfort params show passenger`)",
    )
    lumbar_preload: float | None = setting(
        None,
        unit="N",
        lo=0.0,
        hi=1000.0,
        metavar="N",
        doc="move the lumbar support along the backrest normal after the passenger has "
        "settled until it pushes this force (a settled passenger; 0 = no target; "
        "docs/passenger.md, 'Backrest supports')",
    )
    lumbar_actuation: str | None = setting(
        None,
        choices=LUMBAR_ACTUATIONS,
        doc="F_cL through the lumbar pad (contact: nothing while the pad stands open) or on "
        "L3 along the backrest normal whatever the gap (literal: every output then states "
        "the share of time it pulls through air); default: the passenger's",
    )
    step_rule: StepRule | None = setting(
        None,
        choices=STEP_RULES,
        doc="the RK4 step of the passenger, the scene and the controllers: limit = RK4's "
        "hard stability limit with every one-sided element engaged (1 ms for the initial "
        "stiffness set), margin = a 2x margin on it (0.5 ms; the earlier default); "
        "default: the passenger's (limit; docs/speed.md, 'Step rule (default)')",
    )
    vehicle: Path | None = setting(
        None,
        kind=Path,
        metavar="FILE",
        doc="vehicle parameter file (TOML; template: `ridecomfort params show vehicle`); "
        "default Table 13",
    )
    seat_params: Path | None = setting(
        None,
        kind=Path,
        metavar="FILE",
        doc="seat parameter file (TOML; template: `ridecomfort params show seat`); default "
        "Tables 5 and 9 with the lumbar support moved to push 40 N (docs/passenger.md)",
    )

    def passenger_parameters(self) -> PassengerParameters:
        """The passenger's parameters: the preset or file, with the seat of ``seat_params``
        and the seat adjustments (ParameterError for a missing file or an unknown preset)."""
        value = self.passenger
        if value is not None and is_parameter_file(value):
            if not Path(str(value)).is_file():
                raise ParameterError(
                    f"--passenger {value}: no such file (a preset name or an "
                    f"existing .toml passenger file is allowed)"
                )
            params = load_passenger_file(value)
        else:
            params = passenger_preset(value)
        if self.seat_params is not None:
            params = dataclasses.replace(params, seat=load_seat_file(self.seat_params))
        seat: dict[str, Any] = {}
        if self.lumbar_preload is not None:
            seat.update(
                backrest_lumbar_preload=float(self.lumbar_preload), backrest_lumbar_position=0.0
            )
        if self.lumbar_actuation is not None:
            seat["lumbar_actuation"] = self.lumbar_actuation
        if seat:
            params = dataclasses.replace(params, seat=dataclasses.replace(params.seat, **seat))
        if self.step_rule is not None:
            params = dataclasses.replace(params, step_rule=self.step_rule)
        return params

    def passenger_spec(self) -> str | PassengerParameters:
        """The preset name of the passenger chosen, or its parameters when it is no preset
        (a file, a seat file, a lumbar preload or actuation, the margin step rule)."""
        params = self.passenger_parameters()
        name = preset_name(params)
        return params if name is None else name

    def vehicle_parameters(self) -> VehicleParameters:
        """The vehicle of the ``vehicle`` file (Table 13 without one)."""
        return VehicleParameters() if self.vehicle is None else load_vehicle_file(self.vehicle)

    def seat(self) -> Seat:
        """The seat of the ``seat_params`` file (Tables 5 and 9 without one)."""
        return Seat() if self.seat_params is None else load_seat_file(self.seat_params)

    def sources(self) -> dict[str, Any]:
        """The parameter files by kind (vehicle, seat, passenger; None: none; a passenger
        preset is no file)."""
        pas = self.passenger
        return {
            "vehicle": self.vehicle,
            "seat": self.seat_params,
            "passenger": pas if pas is not None and is_parameter_file(pas) else None,
        }

    def copy_into(self, out: Path, **used) -> dict:
        """Copy the files chosen into ``out/parameters/`` and return their record for the
        result JSON (:func:`parameter_record`; `used` maps a kind to what the run used)."""
        sources = self.sources()
        copy_parameter_files(sources, Path(out))
        return parameter_record(sources, used)

    def study_specs(self) -> tuple[str | dict, dict | None]:
        """(passenger, vehicle) of a resumable study: the preset name or the fields of the
        passenger's parameters; None or the fields of the vehicle file. Both enter the
        study's parameters, so runs with other parameters are never mixed on resume."""
        spec = self.passenger_spec()
        passenger = spec if isinstance(spec, str) else params_dict(spec)
        vehicle = None if self.vehicle is None else params_dict(self.vehicle_parameters())
        return passenger, vehicle


@dataclasses.dataclass(frozen=True)
class TemplateRequest:
    """A complete parameter file to show (``ridecomfort params show``; each field the
    option of its name).

    Examples
    --------
    >>> TemplateRequest("seat", table=True).text().startswith("|")
    True
    """

    kind: str = setting(
        flag="kind", choices=tuple(KINDS), metavar="KIND", doc="one of " + ", ".join(KINDS)
    )
    table: bool = setting(False, doc="print the Markdown provenance table instead of the TOML file")

    def text(self) -> str:
        """The TOML :func:`template` of ``kind`` (every field, its unit, default, allowed
        range and source) or, with ``table``, its Markdown provenance table; ends with a
        newline."""
        text = provenance_table(KINDS[self.kind]()) if self.table else template(self.kind)
        return text + "\n"


__all__ = [
    "KINDS",
    "PARAMETERS_DIR",
    "UNITS",
    "ParameterChoice",
    "TemplateRequest",
    "apply_values",
    "as_record",
    "copy_parameter_files",
    "is_parameter_file",
    "load_file",
    "load_passenger_file",
    "load_seat_file",
    "load_vehicle_file",
    "parameter_record",
    "read_toml",
    "template",
    "to_si",
]
