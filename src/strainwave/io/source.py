"""Read a design file exactly once: a path, ``-`` (stdin), ``/dev/stdin``, a pipe or a FIFO.

The bytes are read once and kept (:attr:`Source.data`), so that ``input.toml`` and the
manifest record exactly what was designed; they are decoded strictly as UTF-8 (a leading
UTF-8 byte-order mark is tolerated and not passed to the TOML parser).  A file that is not
UTF-8 text (UTF-16, binary, another encoding) is an :class:`~strainwave.errors.InputError`
naming the file.
"""

from __future__ import annotations

import codecs
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from ..errors import InputError

__all__ = ["Source", "read_source", "decode_source", "STDIN_NAME"]

#: Display name of the standard input.
STDIN_NAME = "<stdin>"

# directories whose entries stand for the standard input or an open descriptor, not a file
_DESCRIPTOR_DIRS = ("/dev", "/dev/fd", "/proc/self/fd", "/proc/thread-self/fd")


@dataclass(frozen=True)
class Source:
    """A design file as read.

    Attributes
    ----------
    data : bytes
        Every byte read, unchanged (what ``input.toml`` holds).
    text : str
        ``data`` decoded as UTF-8 without a leading byte-order mark (what is parsed).
    name : str
        The name to show in messages: the path as given, or ``<stdin>``.
    base_dir : Path
        The directory relative file names in the design resolve against: the file's
        directory, or the current directory for the standard input, a pipe or a descriptor.
    """

    data: bytes
    text: str
    name: str
    base_dir: Path

    @property
    def exact_text(self) -> str:
        """``data`` decoded as UTF-8 (a byte-order mark kept), so it encodes back to ``data``."""
        return self.data.decode("utf-8")


def _looks_utf16(data: bytes) -> str | None:
    if data.startswith((codecs.BOM_UTF32_LE, codecs.BOM_UTF32_BE)):
        return "UTF-32"
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return "UTF-16"
    sample = data[:200]
    if len(sample) >= 4:
        even, odd = sample[0::2], sample[1::2]
        if odd.count(0) > 0.4 * len(odd) and even.count(0) < 0.1 * len(even):
            return "UTF-16"
        if even.count(0) > 0.4 * len(even) and odd.count(0) < 0.1 * len(odd):
            return "UTF-16"
    return None


def decode_source(data: bytes, name: str) -> str:
    """Decode a design file strictly as UTF-8 (a leading byte-order mark dropped).

    Parameters
    ----------
    data : bytes
        The bytes read.
    name : str
        The file's name, for the message.

    Returns
    -------
    str
        The text, without a byte-order mark.

    Raises
    ------
    InputError
        Not UTF-8 text: UTF-16/32, a NUL byte (binary data) or an invalid UTF-8 sequence; the
        message names ``name``, the offset and what to do.
    """
    enc = _looks_utf16(data)
    if enc is not None:
        raise InputError(name, f"not UTF-8 text (looks like {enc}); save the file as UTF-8")
    nul = data.find(b"\x00")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise InputError(
            name, f"not UTF-8 text (binary data: a NUL byte at offset {nul}, line {line})"
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InputError(
            name,
            f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}, line {line}, "
            "is not valid UTF-8); save the file as UTF-8",
        ) from None
    return text[1:] if text.startswith("\ufeff") else text


def _is_descriptor(path: str) -> bool:
    parent = os.path.dirname(os.path.abspath(path))
    return parent in _DESCRIPTOR_DIRS or parent.startswith("/proc/")


def read_source(config: str, *, stdin: BinaryIO | None = None) -> Source:
    """Read the design file ``config`` once: a path, ``-`` for stdin, a pipe or a FIFO.

    Parameters
    ----------
    config : str
        A file name, ``-`` (the standard input) or a device such as ``/dev/stdin``.
    stdin : binary file, optional
        What ``-`` reads (default ``sys.stdin.buffer``).

    Returns
    -------
    Source
        The bytes, the text to parse, the display name and the base directory.

    Raises
    ------
    InputError
        The file cannot be read (missing, a directory, no permission) or is not UTF-8 text;
        the message names the file.
    """
    cwd = Path.cwd()
    if config == "-":
        stream = stdin if stdin is not None else sys.stdin.buffer
        try:
            data = stream.read()
        except OSError as exc:
            raise InputError(STDIN_NAME, f"cannot read: {exc.strerror or exc}") from None
        return Source(data, decode_source(data, STDIN_NAME), STDIN_NAME, cwd)
    if os.path.isdir(config):
        raise InputError(config, "is a directory, not a design file (give a .toml file)")
    try:
        with open(config, "rb") as fh:
            data = fh.read()
    except IsADirectoryError:
        raise InputError(config, "is a directory, not a design file (give a .toml file)") from None
    except OSError as exc:
        raise InputError(config, f"cannot read: {exc.strerror or exc}") from None
    base = cwd if _is_descriptor(config) else Path(os.path.abspath(config)).parent
    return Source(data, decode_source(data, config), config, base)
