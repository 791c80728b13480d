"""TOML form of the parameter objects (API.md: they round-trip through TOML).

Any class with ``to_dict()`` and ``from_dict()`` gains ``to_toml()`` and ``from_toml()`` by
inheriting :class:`TomlForm`.
"""

from __future__ import annotations

import tomllib

import tomli_w


class TomlForm:
    """Adds ``to_toml()`` / ``from_toml()`` on top of ``to_dict()`` / ``from_dict()``."""

    def to_toml(self) -> str:
        """The object as a TOML document."""
        return tomli_w.dumps(self.to_dict())

    @classmethod
    def from_toml(cls, text: str):
        """Inverse of :meth:`to_toml`; bad values raise ``ValueError`` naming the field."""
        return cls.from_dict(tomllib.loads(text))
