"""Settings: the fields of a run's configuration, each with its doc, unit, range and choices.

A configuration (``SimulateConfig``, ``EvaluateConfig``, ``WeightsParameters``, ...) is a
dataclass whose fields are declared with :func:`setting`. The declaration is the one home
of what a field means, so that

* the Python API checks a configuration with :func:`check` (range, finiteness, choices),
  one :class:`~ridecomfort_mj.errors.ParameterError` line naming the field, its value and
  what is allowed;
* the command line builds its options from the same declarations
  (:func:`ridecomfort_mj.cli.options.add_settings`): the flag is the field's name with
  dashes (``steer_step_deg`` -> ``--steer-step-deg``) unless ``flag`` says otherwise, the
  help is the doc with the unit and the default, and the error names the flag instead.

A field without :func:`setting` is no option (set by the command itself, e.g. the
parameters read from a file).

Examples
--------
>>> import dataclasses
>>> @dataclasses.dataclass(frozen=True)
... class Ride:
...     speed: float = setting(25.0, doc="car speed", unit="m/s", lo=0.0, lo_open=True)
...     mode: str = setting("scene", doc="model", choices=("scene", "car"))
>>> check(Ride(speed=20.0))
Ride(speed=20.0, mode='scene')
>>> check(Ride(speed=-1.0))
Traceback (most recent call last):
...
ridecomfort_mj.errors.ParameterError: speed must be a finite number > 0 m/s, got -1.0
>>> check(Ride(mode="bus"), flags=True)
Traceback (most recent call last):
...
ridecomfort_mj.errors.ParameterError: --mode must be one of scene, car, got 'bus'
>>> describe(Ride)["speed"]
'car speed [m/s] (default 25)'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from ridecomfort_mj.errors import ParameterError

_MISSING: Any = dataclasses.MISSING


@dataclasses.dataclass(frozen=True)
class Setting:
    """What a configuration field is, for its checks and its command-line option.

    Attributes
    ----------
    doc : str
        What the field means (the option's help, without unit and default).
    unit : str
        SI unit of a number ("" for text, a count or a flag).
    lo, hi : float or None
        Allowed range of a number (``lo_open``: strictly above `lo`); None: unbounded.
    choices : sequence of str, or None
        The allowed values of a text field.
    flag : str or None
        The option's spelling (default ``--`` + the name with dashes); ``""``: no option;
        a bool defaulting to True needs one that says what it turns off (``--no-plots``).
    metavar, nargs : str or None
        As argparse's; ``nargs`` ``"+"`` with no flag makes a positional argument.
    append : bool
        The option may be repeated, its values collected into a tuple.
    parse : callable or None
        ``parse(text, flag)`` -> value of an option given as text (a comma list, a range),
        raising ParameterError naming `flag`; None: the type of the default.
    kind : type or None
        The option's type when the default (None) does not tell it (``int``, ``Path``).
    old : str or None
        A former spelling of the flag, accepted for one release (hidden, says it moved).
    exclusive : str or None
        Options with the same key may not be given together.
    show_default : bool
        Append ``(default X)`` to the help.
    """

    doc: str
    unit: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    choices: Sequence[str] | None = None
    flag: str | None = None
    metavar: str | None = None
    nargs: str | None = None
    append: bool = False
    parse: Callable[[str, str], Any] | None = None
    kind: Callable[[str], Any] | None = None
    old: str | None = None
    exclusive: str | None = None
    show_default: bool = True

    def allowed(self) -> str:
        """What the setting allows, as the error says it (``a finite number > 0 m/s``)."""
        if self.choices is not None:
            return "one of " + ", ".join(self.choices)
        u = f" {self.unit}" if self.unit else ""
        rng = []
        if self.lo is not None:
            rng.append(f"{'>' if self.lo_open else '>='} {self.lo:g}{u}")
        if self.hi is not None:
            rng.append(f"<= {self.hi:g}{u}")
        return f"a finite number {' and '.join(rng)}" if rng else "a finite number"

    def check(self, name: str, value: Any) -> None:
        """Raise a one-line ParameterError if `value` is not allowed (None passes: unset)."""
        if value is None:
            return
        if self.choices is not None:
            values = value if isinstance(value, (tuple, list)) else (value,)
            for v in values:
                if v not in self.choices:
                    raise ParameterError(f"{name} must be {self.allowed()}, got {v!r}")
            return
        if self.lo is None and self.hi is None:
            return
        if isinstance(value, (tuple, list)):  # a list option: every value in the range
            for v in value:
                self.check(name, v)
            return
        if isinstance(value, bool):
            raise ParameterError(f"{name} must be {self.allowed()}, got {value!r}")
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be {self.allowed()}, got {value!r}") from None
        lo, hi = self.lo, self.hi
        if (
            not math.isfinite(v)
            or (lo is not None and (v <= lo if self.lo_open else v < lo))
            or (hi is not None and v > hi)
        ):
            raise ParameterError(f"{name} must be {self.allowed()}, got {value!r}")

    def help(self, default: Any) -> str:
        """The option's help: the doc, the unit in brackets and the default."""
        text = self.doc + (f" [{self.unit}]" if self.unit else "")
        if self.show_default and not (
            default is None or isinstance(default, bool) or default in ("", ())
        ):
            shown = ",".join(map(str, default)) if isinstance(default, tuple) else default
            text += f" (default {shown:g})" if isinstance(shown, float) else f" (default {shown})"
        return text


def setting(
    default: Any = _MISSING, *, default_factory: Any = _MISSING, doc: str, **spec: Any
) -> Any:
    """A configuration field with its :class:`Setting` (keywords: the Setting's attributes)."""
    meta = {"setting": Setting(doc=doc, **spec)}
    if default_factory is not _MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def settings(cls: Any) -> Iterator[tuple[dataclasses.Field, Setting]]:
    """The fields of dataclass `cls` (a class or an instance) declared with :func:`setting`."""
    for f in dataclasses.fields(cls):
        s = f.metadata.get("setting")
        if s is not None:
            yield f, s


def flag_of(name: str, s: Setting) -> str:
    """The option's spelling of field `name` (``""``: none; a positional argument: the name)."""
    if s.flag is not None:
        return s.flag
    if s.nargs is not None and s.nargs != "?":
        return name
    return "--" + name.replace("_", "-")


def default_of(f: dataclasses.Field) -> Any:
    """The field's default (its factory called), or None when it has none."""
    if f.default is not _MISSING:
        return f.default
    factory: Any = f.default_factory
    return None if factory is _MISSING else factory()


def check(obj: Any, *, flags: bool = False) -> Any:
    """Check every :func:`setting` field of dataclass instance `obj`; return `obj`.

    The error names the field, or with `flags` the command-line option.

    Raises
    ------
    ParameterError
        ``speed must be a finite number > 0 m/s, got -1.0``.
    """
    for f, s in settings(obj):
        s.check(flag_of(f.name, s) if flags else f.name, getattr(obj, f.name))
    return obj


def parse_texts(obj: Any) -> None:
    """Read each :func:`setting` field of frozen dataclass instance `obj` given as text (a
    command line's value) with its setting's ``parse``: for a configuration's
    ``__post_init__``, so the Python API takes the same text the options do. A bad text
    is a ParameterError naming the option."""
    for f, s in settings(obj):
        v = getattr(obj, f.name)
        if s.parse is not None and isinstance(v, str):
            object.__setattr__(obj, f.name, s.parse(v, flag_of(f.name, s)))


def describe(cls: Any) -> dict[str, str]:
    """Field name -> its help text (doc, unit, default): the documentation of `cls`."""
    return {f.name: s.help(default_of(f)) for f, s in settings(cls)}
