"""TOML form of the parameter objects: they round-trip through TOML and a bad file fails loudly.

Any class with ``to_dict()`` and ``from_dict()`` gains ``to_toml()`` and ``from_toml()`` by
inheriting :class:`TomlForm`.  :func:`table_fields` is the one reader every ``from_dict`` uses:
an unknown or misspelt key and a missing key are errors that name the key (and list the known
ones), so a file never silently means something other than what it says.
"""

from __future__ import annotations

import difflib
import tomllib
from collections.abc import Iterable, Mapping
from typing import Any, Protocol, TypeVar

import tomli_w


class _DictForm(Protocol):
    """What :class:`TomlForm` builds on: a class that converts to and from a plain dict."""

    def to_dict(self) -> dict: ...

    @classmethod
    def from_dict(cls, data: dict) -> Any: ...


_Form = TypeVar("_Form", bound=_DictForm)


class TomlForm:
    """Adds ``to_toml()`` / ``from_toml()`` on top of ``to_dict()`` / ``from_dict()``."""

    def to_toml(self: _DictForm) -> str:
        """Write the object as a TOML document (every field written, nothing left to defaults)."""
        return tomli_w.dumps(self.to_dict())

    @classmethod
    def from_toml(cls: type[_Form], text: str) -> _Form:
        """Inverse of :meth:`to_toml`; bad keys and values raise ``ValueError`` naming them."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"not a valid TOML document: {exc}") from exc
        return cls.from_dict(data)


def table_fields(
    where: str, data, required: Iterable[str], optional: Iterable[str] = ()
) -> dict:
    """Check the keys of one TOML table and return it as a plain dict.

    Parameters
    ----------
    where : str
        The table's name in messages (e.g. ``"Track.pad"``).
    data : mapping
        The table as read.
    required : iterable of str
        Keys that must be present.
    optional : iterable of str
        Keys that may be present.

    Raises
    ------
    ValueError
        If ``data`` is not a table, a key is unknown (the message suggests the closest known key
        and lists all of them) or a required key is missing.
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a table of keys, got {type(data).__name__} {data!r}")
    required, optional = tuple(required), tuple(optional)
    known = required + optional
    for key in data:
        if key not in known:
            close = difflib.get_close_matches(str(key), known, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ValueError(
                f"{where}: unknown key {key!r}{hint}; the known keys are {', '.join(known)}"
            )
    missing = [key for key in required if key not in data]
    if missing:
        raise ValueError(f"{where}: missing key(s) {', '.join(missing)}")
    return dict(data)
