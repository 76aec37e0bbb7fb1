"""The page's state as a URL token: the canonical design dict, compressed.

``?s=TOKEN`` reproduces a design on reload or on another machine: the token is the canonical
design dict (:func:`strainwave.io.canonical.params_to_dict`, every key the design uses, measured
data inline) as compact JSON, deflated and base64url-encoded.  Decoding is bounded (token
length, inflated size) and gives back a plain dict, which goes through the same validation as
any form values.
"""

from __future__ import annotations

import base64
import binascii
import json
import zlib
from typing import Any

from ..errors import InputError

__all__ = ["encode", "decode", "MAX_TOKEN", "MAX_JSON"]

#: characters of a token accepted (a URL of ~200 kB still works in Chromium)
MAX_TOKEN = 200_000
#: bytes of inflated JSON accepted
MAX_JSON = 2_000_000


def encode(design: dict[str, Any]) -> str:
    """A design dict -> URL-safe token."""
    text = json.dumps(design, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    raw = zlib.compress(text.encode("utf-8"), 9)
    return base64.urlsafe_b64encode(raw).decode("ascii").rstrip("=")


def decode(token: str) -> dict[str, Any]:
    """Token -> design dict.

    Raises
    ------
    InputError
        The token is too long, not base64url, not deflated JSON of an object, or inflates to
        more than :data:`MAX_JSON` bytes.
    """
    if len(token) > MAX_TOKEN:
        raise InputError("s", f"state token too long ({len(token)} > {MAX_TOKEN} characters)")
    try:
        raw = base64.urlsafe_b64decode(token + "=" * (-len(token) % 4))
        z = zlib.decompressobj()
        text = z.decompress(raw, MAX_JSON + 1)
        big = len(text) > MAX_JSON or bool(z.unconsumed_tail)
        data = None if big else json.loads(text.decode("utf-8"))
    except (binascii.Error, zlib.error, UnicodeDecodeError, json.JSONDecodeError):
        raise InputError("s", "not a strainwave state token") from None
    if big:
        raise InputError("s", f"state token inflates to more than {MAX_JSON} bytes")
    if not isinstance(data, dict):
        raise InputError("s", "not a strainwave state token")
    return data
