"""Reading the files a user names, without hanging on a FIFO or filling memory from a device.

Every file hvacsim reads because a user named it (a scenario, a data file, a data file to
hash) goes through :func:`read_regular`: it opens the file without blocking and checks its
type on the open descriptor, so a FIFO with no writer, /dev/zero or a directory is
refused at once; a symbolic link to a regular file is read.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

__all__ = ["NotARegularFile", "file_kind", "read_regular"]

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class NotARegularFile(OSError):
    """The path names something other than a regular file (``kind`` says what)."""

    def __init__(self, path: str | Path, kind: str) -> None:
        super().__init__(errno.EINVAL, f"not a regular file but {kind}", str(path))
        self.kind = kind


def file_kind(mode: int) -> str:
    """Name the kind of a file that is not a regular file, from its ``st_mode``."""
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def read_regular(path: str | Path, limit: int | None = None) -> bytes:
    """Return the bytes of the regular file ``path``.

    Parameters
    ----------
    path
        The file.
    limit
        Read at most ``limit + 1`` bytes (so that the caller sees whether the file is
        longer than ``limit``); None: the whole file.

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    NotARegularFile
        If the path is a directory, a FIFO, a device or a socket.
    OSError
        If it cannot be opened or read otherwise (its ``strerror`` says why).
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise
    except OSError as exc:  # e.g. a socket (ENXIO), no permission
        try:
            mode = os.stat(path).st_mode
        except OSError:
            raise exc from None
        if not stat.S_ISREG(mode):
            raise NotARegularFile(path, file_kind(mode)) from None
        raise
    try:
        mode = os.fstat(fd).st_mode
    except BaseException:
        os.close(fd)
        raise
    if not stat.S_ISREG(mode):
        os.close(fd)
        raise NotARegularFile(path, file_kind(mode))
    with os.fdopen(fd, "rb") as fh:
        return fh.read() if limit is None else fh.read(limit + 1)
