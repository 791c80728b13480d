"""Reading the data files a scenario names (measured profiles): where from, what, how much.

Two rules, so that a scenario file from an untrusted source cannot read what it was not meant to:

* :class:`DataFolder` confines the names a scenario file gives to one folder and below (by
  default the scenario file's own): the name is resolved with every symbolic link followed, and
  ``..`` or an absolute path that leads outside is refused.
* :func:`read_text` reads regular files only (not a device such as ``/dev/zero``, a FIFO or a
  folder) of at most :attr:`wheelrail.limits.Limits.data_file_bytes` (64 MiB unless raised).

Errors name the file and the rule, never the file's contents.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from . import limits

__all__ = ["DataFolder", "read_text"]


def read_text(path, what: str, max_bytes: int | None = None, *,
              heading: str | None = None) -> str:
    """Return the text of the regular file ``path`` (UTF-8, a byte-order mark dropped).

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What it is, for messages (e.g. ``"roughness profile"``).
    max_bytes : int, optional
        Largest size accepted, bytes; ``None``: :attr:`Limits.data_file_bytes`.
    heading : str, optional
        The start of every message, the reason following in brackets; ``None``:
        ``"<what> <path>: "`` and the reason.

    Raises
    ------
    ValueError
        The file is missing or unreadable, not a regular file, larger than ``max_bytes`` or not
        UTF-8 text.
    """
    path = Path(path)
    cap = limits.current().data_file_bytes if max_bytes is None else max_bytes

    def refused(reason: str) -> ValueError:
        return ValueError(f"{what} {path}: {reason}" if heading is None else
                          f"{heading} ({reason})")

    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; the check below refuses it.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise refused(f"cannot read it: {exc.strerror or exc}") from exc
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise refused(f"not a regular file; a {what} must be one")
        if info.st_size > cap:
            raise refused(
                f"{info.st_size} bytes, more than the limit of {cap} bytes; raise max_file_bytes"
                " (or wheelrail.limits data_file_bytes) if it is meant"
            )
    except BaseException:
        os.close(fd)
        raise
    with os.fdopen(fd, "rb") as stream:
        data = stream.read(cap + 1)
    if len(data) > cap:  # it grew while being read
        raise refused(f"more than the limit of {cap} bytes")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise refused(f"not UTF-8 text: byte {exc.start} cannot be decoded") from None


class DataFolder:
    """Where a scenario file's data files are read from, and the folder they must lie in.

    Parameters
    ----------
    folder : str or Path
        The folder relative names are taken from (the scenario file's).
    max_bytes : int, optional
        Largest data file read, bytes; ``None``: :attr:`Limits.data_file_bytes`.
    allowed : str or Path, optional
        The folder every data file must lie in (or below); ``None``: ``folder``.  Symbolic
        links are resolved in both before comparing.
    """

    def __init__(self, folder, max_bytes: int | None = None, *, allowed=None):
        self.folder = Path(folder).resolve()
        self.allowed = self.folder if allowed is None else Path(allowed).resolve()
        if max_bytes is not None and (
            isinstance(max_bytes, bool) or not isinstance(max_bytes, int) or max_bytes < 1
        ):
            raise ValueError(
                f"max_file_bytes must be a whole number of bytes >= 1, got {max_bytes!r}"
            )
        self.max_bytes = max_bytes

    def path(self, key: str, name) -> Path:
        """Return the file ``name`` (relative to :attr:`folder`) resolved, if it is allowed.

        ``key`` names where the name was given (e.g. ``"wheelsets[0].roughness[0].file"``).
        """
        if not isinstance(name, str) or not name:
            raise ValueError(f"{key} must be a file name (text), got {name!r}")
        target = (self.folder / name).resolve()
        if not target.is_relative_to(self.allowed):
            raise ValueError(
                f"{key} = {name!r} lies outside {self.allowed}: a scenario file reads data files"
                " in its own folder and below only (load_scenario(..., data_dir=...) allows"
                " another folder)"
            )
        return target

    def read_text(self, key: str, name, what: str) -> tuple[Path, str]:
        """Return the resolved path of ``name`` and its text (see :func:`read_text`)."""
        target = self.path(key, name)
        return target, read_text(target, what, self.max_bytes)
