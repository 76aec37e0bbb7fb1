"""strainwave load: bad input -> named error, exit 2/3, nothing written; a run's load block
validates against its schema."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("skfem")

from strainwave.cli import main


def _seed_with(tmp_path, load: str):
    from strainwave.io.config import preset_text

    p = tmp_path / "d.toml"
    p.write_text(preset_text("seed-L80") + "\n[load]\n" + load, encoding="utf-8")
    return str(p)


@pytest.mark.parametrize(
    "load, key",
    [
        ("torque_Nm = -5\n", "load.torque_Nm"),
        ("torque_Nm = 0\n", "load.torque_Nm"),
        (
            "torque_Nm = 50\n[load.flexspline]\nyoungs_modulus_GPa = 5000\n",
            "load.flexspline.youngs_modulus_GPa",
        ),
        (
            "torque_Nm = 50\n[load.circular_spline]\npoissons_ratio = 0.7\n",
            "load.circular_spline.poissons_ratio",
        ),
        (
            "torque_Nm = 50\n[load.flexspline]\nyield_strength_MPa = 2000\n",
            "load.flexspline.yield_strength_MPa",
        ),
        ("torque_Nm = 50\nface_width_per_section_mm = [1, 2]\n", "load.face_width_per_section_mm"),
        ("torque_Nm = 50\nbogus = 1\n", "load.bogus"),
    ],
)
def test_bad_load_input_exit_2_nothing_written(tmp_path, capsys, load, key) -> None:
    out = tmp_path / "out"
    rc = main(["load", _seed_with(tmp_path, load), "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert key in err and err.count("\n") == 1
    assert not out.exists()


def test_negative_torque_flag_exit_2(tmp_path, capsys) -> None:
    out = tmp_path / "out"
    assert main(["load", "--example", "seed-L80", "--torque", "-1", "--out", str(out)]) == 2
    assert "load.torque_Nm" in capsys.readouterr().err
    assert not out.exists()


def test_torque_beyond_ratcheting_exit_3_nothing_written(tmp_path, capsys) -> None:
    out = tmp_path / "out"
    rc = main(
        ["load", "--example", "seed-L80", "--torque", "100000", "--out", str(out), "--no-figures"]
    )
    err = capsys.readouterr().err
    assert rc == 3 and "ratcheting torque" in err
    assert not out.exists()


def test_run_writes_schema_valid_load_block(tmp_path, capsys) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    from strainwave.load.results import load_schema

    out = tmp_path / "out"
    rc = main(["load", "--example", "seed-L80", "--torque", "100", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    d = json.loads((out / "results.json").read_text())
    assert "sections" in d and "load" in d
    jsonschema.validate(d["load"], load_schema())
    c = d["load"]["cases"][0]
    for k in (
        "torque_Nm",
        "wind_up_rad",
        "loaded_teeth",
        "max_tooth_force_N",
        "max_contact_pressure_MPa",
        "root_stress_MPa",
    ):
        assert k in c
    assert d["load"]["planar"]["cases"][0]["torque_Nm"] == 100
    assert (out / "load_wind_up.png").exists()
    bad = dict(d["load"], cases=[dict(c, equilibrium_error=1.0)])
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, load_schema())
