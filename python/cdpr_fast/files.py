"""Files the package reads and writes: path arguments checked, files written whole or not at all.

A result file is written into a temporary sibling and renamed onto its name only when complete,
so an interrupted or failed write never leaves a truncated file, and an existing file is
replaced only when asked.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Callable
from contextlib import suppress
from pathlib import Path
from typing import BinaryIO

from .errors import InvalidInputError

__all__ = ["path_argument", "write_whole"]

SHOWN = 80
"""Characters of a bad argument quoted in an error message."""


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= SHOWN else text[: SHOWN - 3] + "..."


def path_argument(name: str, value: object, text_api: str | None = None) -> str:
    """The file path ``value`` as a ``str``, or an InvalidInputError naming ``name``.

    ``text_api`` names the function that takes the content instead (for the hint of an error on
    text or bytes given as a path).
    """
    hint = f"for TOML text use {text_api}; " if text_api else ""
    if isinstance(value, (bytes, bytearray)):
        raise InvalidInputError.of(
            name,
            f"expected a file path (str or os.PathLike), got {type(value).__name__} ({hint}decode "
            "a bytes path with os.fsdecode)",
        )
    if not isinstance(value, (str, os.PathLike)):
        raise InvalidInputError.of(
            name, f"expected a file path (str or os.PathLike), got {type(value).__name__}"
        )
    source = os.fspath(value)
    if not isinstance(source, str):  # a PathLike returning bytes
        source = os.fsdecode(source)
    if "\n" in source:
        shown = f"text of {source.count(chr(10)) + 1} lines {_show(source)}"
        raise InvalidInputError.of(
            name, f"expected a file path, got {shown}" + (f" ({hint[:-2]})" if hint else "")
        )
    if not source or "\0" in source:
        raise InvalidInputError.of(name, f"expected a file path, got {_show(source)}")
    return source


def write_whole(target: Path, write: Callable[[BinaryIO], None], *, overwrite: bool = True) -> None:
    """Write a file whole or not at all: into a temporary sibling, then renamed onto ``target``.

    ``write(f)`` writes the content to the binary file ``f``. With ``overwrite=False`` an
    existing ``target`` is refused, also one created while writing (the rename is then a hard
    link, which fails if the name exists, where the file system supports it). Errors are
    InvalidInputError naming ``path``; the temporary file never remains.
    """
    directory = target.parent
    if not directory.is_dir():
        raise InvalidInputError.of("path", f"{target}: directory {str(directory)!r} does not exist")
    if not overwrite and os.path.lexists(target):
        raise _exists_error(target)
    tmp = directory / f".{target.name}.{secrets.token_hex(6)}.tmp"
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
        with os.fdopen(fd, "wb") as f:
            write(f)
            if not f.closed:  # a writer may close the file it was given
                f.flush()
                os.fsync(f.fileno())
        if overwrite:
            os.replace(tmp, target)
        else:
            try:
                os.link(tmp, target)
            except FileExistsError:
                raise _exists_error(target) from None
            except OSError:  # no hard links here: check, then rename
                if os.path.lexists(target):
                    raise _exists_error(target) from None
                os.replace(tmp, target)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise InvalidInputError.of("path", f"{target}: cannot write the file ({reason})") from None
    finally:
        with suppress(OSError):
            tmp.unlink(missing_ok=True)


def _exists_error(target: Path) -> InvalidInputError:
    return InvalidInputError.of(
        "path", f"{target}: the file exists (pass overwrite=True to replace it)"
    )
