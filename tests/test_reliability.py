"""Replay hostile inputs through the CLI: 0 internal errors, 0 tracebacks, 0 user files lost,
0 temporary directories left, 0 results outside the invariants (issue 8's acceptance).

The corpus is fixed (hand-written malformed inputs) plus a deterministic set of mutations of the
seed design (every numeric key set to a hostile value); each run is checked the same way.
"""

import json
import math
import random
import re
from pathlib import Path

import jsonschema
import pytest

from strainwave.cli import main
from strainwave.io.config import preset_text
from strainwave.io.results import results_schema

SEED = preset_text("seed-L80")
# a numerical warning inside a run would be a silent problem: here it is an internal error
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")
USER_FILE = "my-notes.txt"


def _corpus() -> list[tuple[str, bytes]]:
    seed = SEED.encode()
    cases: list[tuple[str, bytes]] = [
        ("empty", b""),
        ("comments", b"# nothing\n# at all\n"),
        ("binary", bytes(range(256)) * 4),
        ("utf16", SEED.encode("utf-16")),
        ("latin1", SEED.replace("seed-L80", "s\u00e9ed").encode("latin-1")),
        ("nul", seed.replace(b"[cup]", b"[cup]\x00")),
        ("toml-syntax", b"[gear\nmodule_mm = 0.5\n"),
        ("top-level-array", b"gear = [1, 2]\n"),
        ("huge-int", seed.replace(b"section_count = 9", b"section_count = " + b"9" * 500)),
        ("nan", seed.replace(b"module_mm = 0.5", b"module_mm = nan")),
        ("inf", seed.replace(b"cup_length_mm = 80.0", b"cup_length_mm = inf")),
        ("float-int", seed.replace(b"section_count = 9", b"section_count = 9.0")),
        ("string-number", seed.replace(b"module_mm = 0.5", b'module_mm = "0.5"')),
        ("bool-number", seed.replace(b"module_mm = 0.5", b"module_mm = true")),
        ("array-number", seed.replace(b"module_mm = 0.5", b"module_mm = [0.5]")),
        ("unknown-key", seed.replace(b"[cup]", b"[cup]\nlength = 3")),
        (
            "unused-key",
            seed.replace(b"[cup]", b"[cup]\nconing_table = {position_mm = [1], w0_mm = [1]}"),
        ),
        ("wrong-tooth-difference", seed.replace(b"= 202", b"= 203")),
        (
            "too-small-deformation",
            seed.replace(b"deformation_coefficient = 1.0", b"deformation_coefficient = 0.05"),
        ),
        (  # the finest inputs on a conjugate CS: its swept boundary needs 12 GB (an involute
            # design stays near 0.3 GB there: its backlash maps go in blocks)
            "memory",
            preset_text("dcta-100-102")
            .encode()
            .replace(
                b"[analysis]\n", b"[analysis]\nbacklash_step_deg = 0.001\nflank_samples = 2000\n"
            ),
        ),
        (
            "blank-inside-root",
            seed.replace(b"[cup]", b"[cup]\ncircular_spline_outer_radius_mm = 52.0"),
        ),
        (
            "table-strings",
            seed.replace(b'shape = "cos2"', b'shape = "table"')
            + b"\n[wave_generator.table]\n"
            + b'phi_deg = ["a", 1, 2, 3, 4, 5, 6, 7]\nw_rel = [1, 1, 1, 1, 1, 1, 1, 1]\n',
        ),
        (
            "table-unsorted",
            seed.replace(b'shape = "cos2"', b'shape = "table"')
            + b"\n[wave_generator.table]\nphi_deg = [0, 20, 10, 30, 40, 50, 60, 70]\n"
            + b"w_rel = [1, 0.5, 0, -0.5, -1, -0.5, 0, 0.5]\n",
        ),
        (
            "measured-missing",
            preset_text("seed-L80-measured")
            .encode()
            .replace(b"seed-L80-measured.csv", b"nope.csv"),
        ),
        (
            "dcta-shift-3",
            preset_text("dcta-100-102")
            .encode()
            .replace(
                b"rim_thickness_mm = 0.5", b"rim_thickness_mm = 0.5\nprofile_shift_flexspline = 3.0"
            )
            .replace(b"section_count = 5", b"section_count = 2"),
        ),
    ]
    return cases


HOSTILE = ["-1", "0", "1e308", "-1e-300", "1000000", '"x"', "[1]", "true", "nan", "2.5"]


def _mutations(n: int, seed: int = 8) -> list[tuple[str, bytes]]:
    rnd = random.Random(seed)
    keys = re.findall(r"^(\w+) = [-0-9.]+$", SEED, re.M)
    out = []
    for i in range(n):
        key = rnd.choice(keys)
        old = re.search(rf"^{key} = ([-0-9.]+)$", SEED, re.M).group(1)
        if rnd.random() < 0.5:  # a plausible edit: the value scaled by 0.9 .. 1.1
            f = rnd.uniform(0.9, 1.1)
            value = str(round(int(old) * f)) if "." not in old else repr(float(old) * f)
        else:
            value = rnd.choice(HOSTILE)
        text = re.sub(rf"^{key} = [-0-9.]+$", f"{key} = {value}", SEED, count=1, flags=re.M)
        out.append((f"{i}:{key}={value}", text.encode()))
    return out


def _replay(tmp_path: Path, name: str, data: bytes) -> dict:
    """One run in a fresh directory that already holds a user's file; what went wrong."""
    work = tmp_path / re.sub(r"\W", "_", name)
    work.mkdir()
    (work / USER_FILE).write_text("mine")
    cfg = work / "design.toml"
    cfg.write_bytes(data)
    out = work / "out"
    import contextlib
    import io

    err, std = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std):
        try:
            code = main(["design", str(cfg), "--out", str(out), "--no-bundle"])
            tb = ""
        except BaseException as exc:  # noqa: BLE001 - a traceback is what we count
            code, tb = -1, f"{type(exc).__name__}: {exc}"
    msg = err.getvalue().strip()
    bad = {
        "internal": "internal error" in msg,
        "traceback": bool(tb) or "Traceback" in msg,
        "lost": (work / USER_FILE).read_text() != "mine",
        "temp": any(p.name.startswith(".") for p in work.iterdir()),
        "exit": code not in (0, 2, 3),
        "lines": code != 0 and len(msg.splitlines()) != 1,
        "partial": code != 0 and out.exists(),
        "invariants": False,
    }
    if code == 0:
        data_ = json.loads((out / "results.json").read_text())
        jsonschema.validate(data_, results_schema())
        z2 = data_["circular_spline"]["tooth_count"]
        for s in data_["sections"]:
            half = 180.0 / z2
            ok = 0 < s["space_width_mm"] and all(
                math.isfinite(s[k]) for k in ("theta2_deg", "theta2_left_deg", "x2")
            )
            bad["invariants"] |= not ok or not (0 < s["theta2_deg"] < 4 * half)
    return {"name": name, "code": code, "msg": msg or tb, **bad}


PROBLEMS = ("internal", "traceback", "lost", "temp", "exit", "lines", "partial", "invariants")


def _check(runs: list[dict]) -> None:
    counts = {p: sum(r[p] for r in runs) for p in PROBLEMS}
    exits = {c: sum(r["code"] == c for r in runs) for c in (0, 2, 3)}
    print(
        f"replayed {len(runs)} inputs: exits {exits}; "
        + ", ".join(f"{counts[p]} {p}" for p in PROBLEMS)
    )
    offenders = [r for r in runs if any(r[p] for p in PROBLEMS)]
    assert not offenders, offenders[:3]


def test_hostile_corpus(tmp_path):
    runs = [_replay(tmp_path, n, d) for n, d in _corpus()]
    _check(runs)
    by = {r["name"]: r for r in runs}
    assert by["empty"]["code"] == 2 and "missing required keys" in by["empty"]["msg"]
    assert by["utf16"]["code"] == 2 and "UTF" in by["utf16"]["msg"]
    assert by["memory"]["code"] == 2 and "STRAINWAVE_MEMORY_LIMIT_GB" in by["memory"]["msg"]
    assert by["too-small-deformation"]["code"] == 3
    assert by["dcta-shift-3"]["code"] in (0, 3)


def test_mutated_seed_quick(tmp_path):
    _check([_replay(tmp_path, n, d) for n, d in _mutations(12)])


@pytest.mark.slow
def test_mutated_seed_many(tmp_path):
    _check([_replay(tmp_path, n, d) for n, d in _mutations(80, seed=80)])
