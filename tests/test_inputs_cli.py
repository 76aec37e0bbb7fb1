"""Bad input gets a specific error; the CLI prints one line, exits non-zero, writes nothing."""

import json
import subprocess
import sys

import jsonschema
import pytest

from strainwave import DesignError, InputError, design, loads_config
from strainwave.cli import main
from strainwave.io.config import preset_text
from strainwave.io.results import dumps_result, results_schema

BASE = preset_text("seed-L80")


def with_line(section: str, line: str) -> str:
    """The seed preset with ``line`` added to / replacing a key in ``[section]``."""
    key = line.split("=")[0].strip()
    out, cur = [], None
    for ln in BASE.splitlines():
        if ln.startswith("["):
            cur = ln.strip("[]")
        if cur == section and ln.split("=")[0].strip() == key:
            continue
        out.append(ln)
        if ln == f"[{section}]":
            out.append(line)
    return "\n".join(out) + "\n"


BAD = [
    ("gear", "module_mm = -0.5", r"gear\.module_mm: got -0\.5 mm; valid range is \[0\.05, 10\] mm"),
    ("gear", 'module_mm = "half"', r"gear\.module_mm: must be a number, got str"),
    ("gear", "tooth_count_flexspline = 200.5", r"tooth_count_flexspline: must be an integer"),
    (
        "gear",
        "tooth_count_circular_spline = 203",
        r"tooth difference z2 - z1 must be a positive multiple of the wave count, got 3",
    ),
    ("gear", "tooth_count_circular_spline = 198", r"got -2 .* for 2 waves"),
    ("gear", "pressure_angle_deg = 55", r"pressure_angle_deg: got 55.* \[10, 40\] deg"),
    ("gear", "profile_shift_flexspline = 9", r"profile_shift_flexspline: got 9"),
    ("gear", "neutral_radius_mm = 51.0", r"neutral_radius_mm: .*below the FS tooth root"),
    (
        "gear",
        "flexspline_tip_radius_mm = 50.0",
        r"flexspline_tip_radius_mm: got 50 mm; valid range is \(50\.825, 52\] mm",
    ),
    ("gear", "modul_mm = 0.5", r"gear\.modul_mm: unknown key; did you mean 'module_mm'\?"),
    ("gear", "circular_spline_radii_follow_shift = 1", r"must be true or false"),
    ("wave_generator", 'shape = "ellipse"', r"wave_generator\.shape: got 'ellipse'; valid options"),
    ("wave_generator", "deformation_coefficient = 0", r"deformation_coefficient: got 0"),
    (
        "wave_generator",
        "installation_angle_deg = 25",
        r"installation_angle_deg: is used only with wave_generator\.shape = \"four_roller\"",
    ),
    ("cup", "face_width_mm = 90", r"face_width_mm: .*shorter than the cup length 80"),
    ("cup", "section_count = 1", r"section_count: got 1; valid range is \[2, 101\]"),
    ("cup", "reference_section = 12", r"reference_section: got 12; valid range is \[1, 9\]"),
    ("cup", 'coning = "parabolic"', r"cup\.coning: got 'parabolic'; valid options"),
    ("analysis", "backlash_threshold_um = -1", r"backlash_threshold_um: got -1"),
    ("analysis", 'kinematics = "exactly"', r"analysis\.kinematics: got 'exactly'; valid options"),
    ("analysis", "flank_samples = 3", r"flank_samples: got 3"),
]


@pytest.mark.parametrize("section,line,message", BAD, ids=[b[1].split("=")[0].strip() for b in BAD])
def test_bad_input_messages(section, line, message):
    with pytest.raises(InputError, match=message):
        loads_config(with_line(section, line))


def test_unknown_section_and_toml_syntax():
    with pytest.raises(InputError, match=r"^gearr: unknown key; did you mean 'gear'\?"):
        loads_config(BASE.replace("[gear]", "[gearr]"))
    with pytest.raises(InputError, match="not valid TOML"):
        loads_config("[gear\n")


def test_too_small_deformation_is_a_design_error():
    p = loads_config(with_line("wave_generator", "deformation_coefficient = 0.05"))
    with pytest.raises(DesignError, match=r"section 1 .*no conjugate contact"):
        design(p)


def test_too_large_deformation_is_a_design_error():
    p = loads_config(with_line("wave_generator", "deformation_coefficient = 1.5"))
    with pytest.raises(DesignError, match="radial clearance"):
        design(p)


def _run_cli(tmp_path, *args):
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "strainwave", *args, "--out", str(out)],
        capture_output=True,
        text=True,
    )
    return proc, out


@pytest.mark.parametrize(
    "line,section,code",
    [
        ("tooth_count_circular_spline = 203", "gear", 2),
        ("modul_mm = 0.5", "gear", 2),
        ("deformation_coefficient = 0.05", "wave_generator", 3),
    ],
)
def test_cli_bad_input_one_line_no_output(tmp_path, line, section, code):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(with_line(section, line))
    proc, out = _run_cli(tmp_path, "design", str(cfg), "--no-bundle")
    assert proc.returncode == code
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("strainwave: ")
    assert "Traceback" not in proc.stderr
    assert not out.exists()
    assert not any(p.name.startswith(".out.") for p in tmp_path.iterdir())


def test_cli_missing_file_and_unknown_preset(tmp_path):
    proc, out = _run_cli(tmp_path, "design", str(tmp_path / "nope.toml"))
    assert proc.returncode == 2 and "cannot read" in proc.stderr and not out.exists()
    proc, out = _run_cli(tmp_path, "design", "--example", "seed-L8")
    assert proc.returncode == 2 and "did you mean 'seed-L80'" in proc.stderr


def test_cli_design_writes_valid_results(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["design", "--example", "seed-L80", "--out", str(out), "--no-bundle"]) == 0
    table = capsys.readouterr().out
    assert "meshing zone" in table and "1.0786" in table
    data = json.loads((out / "results.json").read_text())
    jsonschema.validate(data, results_schema())
    s1 = data["sections"][0]
    assert s1["index"] == 1 and s1["theta2_deg"] == pytest.approx(1.0786, abs=7e-4)
    assert data["meshing_zone_deg"]["spatial"] >= 1.5 * data["meshing_zone_deg"]["planar"]
    assert (out / "input.toml").read_text() == preset_text("seed-L80")


def test_schema_rejects_a_broken_file(seed80):
    data = json.loads(dumps_result(seed80))
    del data["sections"][0]["theta2_deg"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, results_schema())


def test_examples_show_round_trips(capsys):
    assert main(["examples"]) == 0
    assert "seed-L80" in capsys.readouterr().out
    assert main(["examples", "--show", "seed-L50"]) == 0
    text = capsys.readouterr().out
    assert loads_config(text).cup.cup_length == 50.0


def test_import_does_not_load_cad_or_plotting():
    code = (
        "import sys, strainwave; loader = 'strainwave.io.config' in sys.modules; "
        "strainwave.design(strainwave.load_preset('seed-L80')); "
        "bad = [m for m in ('OCP', 'build123d', 'matplotlib', 'ezdxf', 'trimesh') "
        "if m in sys.modules]; print(loader, bad)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    # the TOML loader is loaded on first use only; CAD and plotting never by the core
    assert out.stdout.strip() == "False []"
