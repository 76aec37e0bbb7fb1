"""Regenerate the parameter table of docs/formats.md from the field spec."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from strainwave.params.spec import markdown_table

BEGIN = "<!-- BEGIN PARAMETER TABLE (generated) -->"
END = "<!-- END PARAMETER TABLE -->"


def render(text: str) -> str:
    """``text`` (docs/formats.md) with the generated table between the markers."""
    pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
    return pattern.sub(lambda _: f"{BEGIN}\n{markdown_table()}{END}", text)


if __name__ == "__main__":
    path = Path(__file__).resolve().parent.parent / "docs" / "formats.md"
    new = render(path.read_text(encoding="utf-8"))
    path.write_text(new, encoding="utf-8")
    sys.stdout.write(f"wrote the parameter table into {path}\n")
