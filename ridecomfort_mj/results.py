"""Typed results: the base class every study result derives from.

A result is a frozen dataclass. Its fields carry the numbers a study produced, each with
its unit in the field's metadata (``value(unit=..., key=...)``), so that

* ``result.to_dict()`` / ``result.to_json()`` write the JSON file the command has always
  written: a field is written under its ``key`` (the file's established name, often with
  the unit in it, e.g. ``"arc_reduction_pct"``) or, without one, under its own name;
* ``Result.from_json(text)`` / ``from_dict(d)`` read such a file back into the same typed
  object (arrays come back as ``numpy.ndarray``, tuples as tuples, nested results as
  results): ``type(r).from_json(r.to_json()) == r`` (two results are equal when they
  write the same file);
* ``Result.field_units()`` lists every field's unit (``"1"`` for a ratio or a count, ``""`` for
  text).

Three things a file may need, declared, not coded per result: ``value(omit_none=True)``
leaves a key out while its value is None; ``side(doc)`` is a field the result carries
for its figures and other files (runs, arrays) that is neither written nor compared; the
class variable ``rest`` names a dict field holding the keys a result does not type yet
(written flat after the typed ones, filled with the unknown keys on reading). ``encode``
is the JSON form of one value (a strict-JSON file overrides it).

The conversion follows the annotations, so a subclass only declares fields. Supported
annotations: ``float``, ``int``, ``str``, ``bool``, ``numpy.ndarray``, another dataclass,
``X | None``, ``tuple[X, ...]``, ``tuple[X, Y]``, ``list[X]``, ``dict[str, X]`` and ``Any``
(written as it is, read as JSON gives it).

Examples
--------
>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Ride(Result):
...     speed: float = value(unit="m/s", key="speed_mps")
...     arc: float = value(unit="J")
>>> r = Ride(speed=20.0, arc=0.5)
>>> r.to_dict()
{'speed_mps': 20.0, 'arc': 0.5}
>>> Ride.from_json(r.to_json()) == r
True
>>> Ride.field_units()
{'speed': 'm/s', 'arc': 'J'}
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from typing import Any, ClassVar, TypeVar

import numpy as np

from ridecomfort_mj.errors import ParameterError

R = TypeVar("R", bound="Result")

_MISSING = dataclasses.MISSING


def value(
    *,
    unit: str = "",
    key: str | None = None,
    default: Any = _MISSING,
    doc: str = "",
    omit_none: bool = False,
):
    """A result field with its unit, its JSON key (when the file's name differs from the
    field's) and, optionally, a default (use ``default_factory``-free immutables only).
    With `omit_none` the key is left out of the file while the value is None (files that
    never had the key keep not having it)."""
    meta = {"unit": unit, "key": key, "doc": doc, "omit_none": omit_none}
    if default is _MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def side(doc: str = ""):
    """A field the result carries for its figures and files (runs, arrays, the contents
    of other files) that is neither written to its JSON nor compared; None when the result
    was read back from JSON."""
    return dataclasses.field(
        default=None, compare=False, repr=False, metadata={"unit": "", "doc": doc, "side": True}
    )


def _plain(obj: Any) -> Any:
    """JSON-ready form of `obj` (arrays to lists, numpy scalars to Python, results to dicts)."""
    if isinstance(obj, Result):
        return obj.to_dict()
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "__fspath__"):
        return str(obj)
    return obj


def _parse(tp: Any, data: Any, where: str) -> Any:
    """`data` (as JSON gives it) converted to annotation `tp`."""
    if tp is Any or tp is object:
        return data
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if data is None and type(None) in args:
            return None
        rest = [a for a in args if a is not type(None)]
        if len(rest) == 1:
            return _parse(rest[0], data, where)
        return data
    if data is None:
        if tp is float:
            return math.nan  # a NaN written as null by a strict JSON writer
        return None
    if tp is np.ndarray:
        return np.asarray(data, dtype=float)
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        if issubclass(tp, Result):
            return tp.from_dict(data)
        hints = typing.get_type_hints(tp)
        return tp(**{k: _parse(hints.get(k, Any), v, f"{where}.{k}") for k, v in data.items()})
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_parse(args[0], v, where) for v in data)
        if args:
            return tuple(_parse(a, v, where) for a, v in zip(args, data))
        return tuple(data)
    if origin is list:
        return [_parse(args[0] if args else Any, v, where) for v in data]
    if origin is dict:
        vt = args[1] if len(args) == 2 else Any
        return {k: _parse(vt, v, f"{where}[{k!r}]") for k, v in data.items()}
    if tp is float:
        return float(data)
    if tp is int:
        return int(data)
    if tp is bool:
        return bool(data)
    if tp is str:
        return str(data)
    return data


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    return bool(a == b)


@dataclasses.dataclass(frozen=True, eq=False)
class Result:
    """Base of the typed study results (see the module's docstring)."""

    #: Name of the JSON file a writer puts the result in (``None``: the command decides).
    json_name: ClassVar[str | None] = None
    #: The field (a dict) that holds the file's keys the result does not type: written
    #: flat after the typed fields, and where unknown keys go on reading (``None``: every
    #: key is typed and an unknown one is refused).
    rest: ClassVar[str | None] = None

    @staticmethod
    def encode(v: Any) -> Any:
        """The JSON form of one value: arrays to lists, numpy scalars to Python, NaN kept (a
        strict-JSON file overrides it with an encoder that writes NaN as null)."""
        return _plain(v)

    @classmethod
    def _written(cls) -> list[dataclasses.Field]:
        """The fields written under their own key: not side fields, not :attr:`rest`."""
        return [
            f for f in dataclasses.fields(cls) if not f.metadata.get("side") and f.name != cls.rest
        ]

    @classmethod
    def _keys(cls) -> list[tuple[str, str]]:
        """(field name, JSON key) pairs in field order."""
        return [(f.name, f.metadata.get("key") or f.name) for f in cls._written()]

    def to_dict(self) -> dict[str, Any]:
        """The JSON-ready dict, under the file's keys (then :attr:`rest`'s keys)."""
        out = {}
        for f in self._written():
            v = getattr(self, f.name)
            if v is None and f.metadata.get("omit_none"):
                continue
            out[f.metadata.get("key") or f.name] = self.encode(v)
        if self.rest is not None:
            out.update(self.encode(getattr(self, self.rest) or {}))
        return out

    def to_json(self, indent: int | None = 2) -> str:
        """`to_dict` as JSON text (NaN written as ``NaN``, as Python's json does)."""
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_dict(cls: type[R], data: dict[str, Any]) -> R:
        """The result written by `to_dict`; keys it does not know go to :attr:`rest` or,
        without one, are refused by name."""
        if not isinstance(data, dict):
            raise ParameterError(f"{cls.__name__}: expected a JSON object, got {type(data)}")
        hints = typing.get_type_hints(cls)
        by_key = {key: name for name, key in cls._keys()}
        unknown = sorted(set(data) - set(by_key))
        if unknown and cls.rest is None:
            raise ParameterError(
                f"{cls.__name__}: unknown keys {unknown}; allowed: {sorted(by_key)}"
            )
        kwargs: dict[str, Any] = {}
        for key, raw in data.items():
            if key in by_key:
                name = by_key[key]
                kwargs[name] = _parse(hints.get(name, Any), raw, f"{cls.__name__}.{name}")
        if cls.rest is not None:
            kwargs[cls.rest] = {k: data[k] for k in data if k not in by_key}
        missing = [  # by the file's key: what a reader of the file looks for
            f.metadata.get("key") or f.name
            for f in cls._written()
            if f.name not in kwargs and f.default is _MISSING and f.default_factory is _MISSING
        ]
        if missing:
            raise ParameterError(f"{cls.__name__}: missing keys {missing}")
        return cls(**kwargs)

    @classmethod
    def from_json(cls: type[R], text: str) -> R:
        """The result written by `to_json`."""
        return cls.from_dict(json.loads(text))

    @classmethod
    def field_units(cls) -> dict[str, str]:
        """Every field's unit, by field name."""
        return {f.name: f.metadata.get("unit", "") for f in dataclasses.fields(cls)}

    def __eq__(self, other: object) -> bool:
        """Equal when they write the same file (side fields are not compared)."""
        if type(other) is not type(self):
            return NotImplemented
        return _equal(self.to_dict(), other.to_dict())

    __hash__ = None  # type: ignore[assignment]  # results hold arrays: not hashable


__all__ = ["Result", "side", "value"]
