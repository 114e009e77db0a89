"""Typed configuration: frozen pydantic dataclasses in strict mode, read from TOML with bounded, UTF-8 input.

Every field declares its type and range in its annotation (:func:`number`, :func:`integer`, :func:`pair`,
:data:`Names`, ``Literal[...]``, ``bool``, ``dict[str, ...]``); pydantic checks them in strict mode (``"false"``
is not a bool, 2.5 is not an int, NaN and infinity are not numbers, an unknown key is an error), and
:func:`config_dataclass` turns its errors into liftpin's :class:`InvalidFieldError` / :class:`UnknownNameError`,
whose "allowed ..." text is derived from the same annotation (:func:`describe`): one source of truth for the
type, the range and the message. Cross-field checks live in each class's ``__post_init__``.

The classes stay ordinary dataclasses for the rest of liftpin: ``dataclasses.asdict`` and ``dataclasses.replace``
work (``replace`` validates again).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
import tomllib
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

from pydantic import BeforeValidator, ConfigDict, Field, ValidationError
from pydantic.dataclasses import dataclass as pydantic_dataclass
from pydantic.fields import FieldInfo

from liftpin.exceptions import InputFileError, InvalidFieldError, LiftpinError, UnknownNameError, shorten, shorten_path

PSEUDO_FILE_SYSTEMS = (Path("/proc"), Path("/sys"), Path("/dev"))  # not read, not written (may block)

T = TypeVar("T")

CONFIG = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False)
MAX_FILE_BYTES = 1_000_000  # [bytes] largest pipeline, subject or experiment file read
MAX_DEPTH = 8  # deepest nesting of tables/arrays accepted in a TOML file (liftpin's files use 3)

UNITS = {"_m": "m", "_N": "N", "_s": "s", "_deg": "deg", "_rad": "rad", "_kg": "kg", "_years": "years",
         "_z": "(z-score)"}  # unit of a field, from the suffix of its name


# --- field types ----------------------------------------------------------------------------------------------

def _list_to_tuple(value: object) -> object:
    return tuple(value) if isinstance(value, list) else value


def number(lo: float, hi: float, *, open_lo: bool = False) -> Any:
    """A finite float (an int is accepted) in [lo, hi], or (lo, hi] with ``open_lo``."""
    return Annotated[float, Field(gt=lo, le=hi) if open_lo else Field(ge=lo, le=hi)]


def integer(lo: int, hi: int) -> Any:
    """An int in [lo, hi] (a float such as 2.5 or 31.0 is not accepted)."""
    return Annotated[int, Field(ge=lo, le=hi)]


def pair(lo: float, hi: float) -> Any:
    """Exactly two finite numbers, each in [lo, hi] (a TOML array; the order is checked by the section)."""
    item = number(lo, hi)
    return Annotated[tuple[item, item], BeforeValidator(_list_to_tuple)]


def numbers(lo: float, hi: float, min_length: int = 1, max_length: int = 8) -> Any:
    """A TOML array of ``min_length`` to ``max_length`` finite numbers, each in [lo, hi]."""
    return Annotated[tuple[number(lo, hi), ...], BeforeValidator(_list_to_tuple),
                     Field(min_length=min_length, max_length=max_length)]


Names = Annotated[tuple[str, ...], BeforeValidator(_list_to_tuple)]  # a TOML array of strings (not one string)


# --- the dataclass decorator and its error translation --------------------------------------------------------

def config_dataclass(prefix: str | None = None):
    """Make ``cls`` a frozen, strict pydantic dataclass whose construction raises liftpin errors.

    ``prefix`` (e.g. ``"subject"``) is put before the field names in messages; task sections get theirs from
    :func:`from_table`, which knows the section.
    """

    def wrap(cls: type[T]) -> type[T]:
        pcls = pydantic_dataclass(frozen=True, config=CONFIG)(cls)
        init = pcls.__init__

        @functools.wraps(init)
        def __init__(self, *args: Any, **kwargs: Any) -> None:  # noqa: N807
            try:
                init(self, *args, **kwargs)
            except ValidationError as err:
                raise translate(pcls, err, prefix) from None
            except InvalidFieldError as err:  # raised by __post_init__ outside pydantic's wrapping
                raise _prefixed(err, prefix) from None

        pcls.__init__ = __init__
        return pcls

    return wrap


def _prefixed(err: InvalidFieldError, prefix: str | None) -> InvalidFieldError:
    if not prefix or err.field.startswith(f"{prefix}."):
        return err
    return InvalidFieldError(f"{prefix}.{err.field}", err.value, err.allowed)


def _loc_text(loc: tuple) -> str:
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def translate(cls: type, err: ValidationError, prefix: str | None = None) -> LiftpinError:
    """The first error of ``err`` as an :class:`InvalidFieldError` naming the field, its value and what is allowed."""
    first = err.errors(include_url=False)[0]
    kind, loc = first["type"], tuple(first["loc"])
    if kind == "value_error":  # raised in __post_init__ (cross-field check)
        inner = first.get("ctx", {}).get("error")
        if isinstance(inner, InvalidFieldError):
            return _prefixed(inner, prefix)
        if isinstance(inner, LiftpinError):
            return inner
    names = [f.name for f in dataclasses.fields(cls)]
    section = prefix or cls.__name__
    if kind == "unexpected_keyword_argument":
        return UnknownNameError(f"key in [{section}]", str(loc[0]), names)
    if kind == "unexpected_positional_argument":
        return InvalidFieldError(section, first["input"], f"at most {len(names)} values ({', '.join(names)})")
    field = _loc_text(loc) or section
    if prefix:
        field = f"{prefix}.{field}"
    if kind == "missing" and len(loc) == 1:
        return InvalidFieldError(field, None, f"a value (required): {describe_field(cls, loc[0])}")
    value = first.get("input")
    value = list(value) if isinstance(value, tuple) else value  # as written in TOML (a list made a tuple)
    if kind == "missing":  # a list too short: show the whole list
        field = f"{prefix}.{loc[0]}" if prefix else str(loc[0])
        return InvalidFieldError(field, value, describe_field(cls, loc[0]))
    if loc and loc[0] in cls.__pydantic_fields__:
        return InvalidFieldError(field, value, describe_field(cls, loc[0]))
    return InvalidFieldError(field, value, shorten(first["msg"]))


def describe_field(cls: type, name: str) -> str:
    """What field ``name`` of ``cls`` accepts, e.g. ``a finite number in (0.0, 2.0] m``."""
    info = cls.__pydantic_fields__[name]
    unit = next((u for suffix, u in UNITS.items() if name.endswith(suffix)), "")
    return describe(info.annotation, info.metadata, unit)


def _number_text(value: float) -> str:
    text = repr(value)
    return text if len(text) <= 8 else f"{value:.6g}"


def _range(metadata: list) -> str:
    bounds = {}
    for item in metadata:
        for key in ("ge", "gt", "le", "lt"):
            if getattr(item, key, None) is not None:
                bounds[key] = getattr(item, key)
    if not bounds:
        return ""
    text = {key: _number_text(value) for key, value in bounds.items()}
    lo = f"[{text['ge']}" if "ge" in text else (f"({text['gt']}" if "gt" in text else "(-inf")
    hi = f"{text['le']}]" if "le" in text else (f"{text['lt']})" if "lt" in text else "inf)")
    return f" in {lo}, {hi}"


def describe(tp: Any, metadata: list | tuple = (), unit: str = "") -> str:
    """Plain-words description of an annotation: type, range and unit."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    unit_text = f" {unit}" if unit else ""
    if origin is Annotated:
        extra = [m for a in args[1:] for m in (a.metadata if isinstance(a, FieldInfo) else [a])]
        return describe(args[0], [*metadata, *extra], unit)
    if origin in (typing.Union, types.UnionType):
        kept = [a for a in args if a is not type(None)]
        return describe(kept[0], metadata, unit) if len(kept) == 1 else " or ".join(describe(a) for a in kept)
    if tp is bool:
        return "true or false (a TOML boolean, not a string)"
    if origin is Literal:
        return f"one of {args}"
    if tp is int:
        return f"an integer{_range(metadata)}"
    if tp is float:
        return f"a finite number{_range(metadata)}{unit_text}"
    if tp is str:
        return "a string"
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        return f"a list of {describe(args[0]).removeprefix('a ')}s"
    if origin is tuple:
        return f"a list of {len(args)} values [lower, upper], each {describe(args[0], (), unit)}"
    if origin is dict:
        return f"a table of name = {describe(args[1], (), unit)}"
    if dataclasses.is_dataclass(tp):
        return f"a [{tp.__name__.lower()}] table"
    return getattr(tp, "__name__", str(tp))


def check_order(field: str, bounds: tuple[float, float], unit: str = "") -> None:
    """Raise unless ``bounds`` is [lower, upper] with lower <= upper."""
    if bounds[1] < bounds[0]:
        raise InvalidFieldError(f"{field}[1]", bounds[1], f">= {field}[0] ({bounds[0]}{' ' + unit if unit else ''})"
                                ": bounds are [lower, upper]")


def from_table(cls: type[T], table: object, section: str, source: str | None = None) -> T:
    """``cls(**table)`` with unknown keys and bad values reported as ``section.key`` in ``source``."""
    if table is None:
        table = {}
    if not isinstance(table, dict):
        raise InvalidFieldError(section, table, f"a table [{section}] of keys (not a {_toml_type(table)})", source)
    names = [f.name for f in dataclasses.fields(cls)]  # type: ignore[arg-type]
    retired = getattr(cls, "__retired__", {})
    for key in table:
        if key in retired:
            raise InvalidFieldError(f"{section}.{key}", table[key], retired[key], source)
        if key not in names:
            raise UnknownNameError(f"key in [{section}]", key, names, source)
    try:
        return cls(**table)
    except InvalidFieldError as err:
        raise InvalidFieldError(f"{section}.{err.field}", err.value, err.allowed, source) from None
    except UnknownNameError as err:
        raise UnknownNameError(err.kind, err.name, err.valid, source) from None


def _toml_type(value: object) -> str:
    return {list: "list", str: "string", int: "integer", float: "number", bool: "boolean"}.get(
        type(value), type(value).__name__)


# --- reading files --------------------------------------------------------------------------------------------

def is_file(path: str | os.PathLike) -> bool:
    """``Path(path).is_file()`` that is False (not an exception) for a name too long or with a NUL byte."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def read_text(path: Path, what: str, max_bytes: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of ``path`` (a ``what`` file), or an :class:`InputFileError` saying why not."""
    try:
        if not path.is_file():
            state = "is not a file" if path.exists() else "does not exist"
            raise InputFileError(f"{what} {shorten_path(path)} {state}")
        real = Path(os.path.realpath(path))
        if any(real.is_relative_to(root) for root in PSEUDO_FILE_SYSTEMS):
            raise InputFileError(f"{what} {shorten_path(path)}: refusing to read from {real.parts[1]} (not a real "
                                 "file)")
        size = path.stat().st_size
        if size > max_bytes:
            raise InputFileError(f"{what} {shorten_path(path)} is too large ({size} bytes; at most {max_bytes})")
        data = path.read_bytes()
    except (OSError, ValueError) as err:  # permission denied, name too long, embedded NUL, ...
        raise InputFileError(f"cannot read {what} {shorten_path(path)}: {getattr(err, 'strerror', None) or err}") \
            from None
    if len(data) > max_bytes:
        raise InputFileError(f"{what} {shorten_path(path)} is too large (more than {max_bytes} bytes)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise InputFileError(f"{what} {shorten_path(path)} is not UTF-8 text: byte 0x{data[err.start]:02x} on line "
                             f"{line} (save the file as UTF-8)") from None


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """Parse TOML text with a clean error for bad syntax, too much nesting or a non-TOML file."""
    if "\x00" in text:
        raise InputFileError(f"{shorten_path(source)} is not valid TOML: it contains a NUL byte (a binary file?)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InputFileError(f"{shorten_path(source)} is not valid TOML: {shorten(str(err))}") from None
    except ValueError as err:  # an integer of more than 4300 digits (Python's int/str conversion limit)
        reason = "an integer with more than 4300 digits" if "digits" in str(err) else shorten(str(err), 60)
        raise InputFileError(f"{shorten_path(source)} is not valid TOML for liftpin: {reason}") from None
    except RecursionError:
        raise InputFileError(f"{shorten_path(source)} is not valid TOML for liftpin: arrays or tables nested too "
                             f"deeply (at most {MAX_DEPTH} levels)") from None
    _check_depth(data, source)
    return data


def _check_depth(data: object, source: str) -> None:
    stack = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise InputFileError(f"{shorten_path(source)}: arrays or tables nested too deeply (at most {MAX_DEPTH} "
                                 "levels)")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for v in value.values())
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """Read and parse a TOML file (UTF-8, at most :data:`MAX_FILE_BYTES`, nesting bounded)."""
    return parse_toml(read_text(path, what), str(path))


# --- kept for callers outside the configuration classes --------------------------------------------------------

def check_number(field: str, value: object, lo: float, hi: float, unit: str = "",
                 open_lo: bool = False) -> None:
    """Raise :class:`InvalidFieldError` unless ``value`` is a finite number in [lo, hi] (or (lo, hi])."""
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if open_lo else value >= lo) and value <= hi
    if not ok:
        bracket = "(" if open_lo else "["
        raise InvalidFieldError(field, value, f"a finite number in {bracket}{lo}, {hi}] {unit}".rstrip())


def check_choice(field: str, value: object, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise InvalidFieldError(field, value, f"one of {choices}")
