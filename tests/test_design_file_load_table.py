"""One design file for every command: a ``[load]`` table (the load rating's inputs) is accepted
and checked by the design loader, ignored by the design, and kept in ``input.toml``."""

from __future__ import annotations

import pytest

from strainwave.cli import main
from strainwave.errors import InputError
from strainwave.io.config import loads_config, preset_text

LOAD = "\n[load]\ntorque_Nm = [20, 50]\nphases = 8\n[load.flexspline]\nyoungs_modulus_GPa = 200\n"


def test_a_load_table_leaves_the_design_parameters_unchanged():
    base = preset_text("seed-L80")
    assert loads_config(base + LOAD) == loads_config(base)
    # torque_Nm may be left to `strainwave load --torque`
    assert loads_config(base + "\n[load]\nphases = 8\n") == loads_config(base)


@pytest.mark.parametrize(
    "table, key, words",
    [
        ("[load]\ntorqe_Nm = 5\n", "load.torqe_Nm", "unknown key"),
        ("[load]\ntorque_Nm = -5\n", "load.torque_Nm", "-5"),
        (
            "[load.flexspline]\nyoungs_modulus_GPa = 5000\n",
            "load.flexspline.youngs_modulus_GPa",
            "1200",
        ),
        ("[load]\nphases = 2.5\n", "load.phases", "2.5"),
        ("[load]\nstiffness_limits_Nm = [40, 20]\n", "load.stiffness_limits_Nm", "T1 < T2"),
    ],
)
def test_a_bad_load_table_is_the_same_named_error_as_in_strainwave_load(table, key, words):
    with pytest.raises(InputError) as exc:
        loads_config(preset_text("seed-L80") + "\n" + table)
    assert exc.value.parameter == key
    assert words in str(exc.value)


def test_a_load_table_that_is_not_a_table():
    with pytest.raises(InputError, match="must be a table"):
        loads_config("load = 3\n" + preset_text("seed-L80"))


def test_the_design_command_runs_a_file_with_a_load_table(tmp_path, capsys):
    src = tmp_path / "d.toml"
    src.write_text(preset_text("seed-L80") + LOAD, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["design", str(src), "--out", str(out), "--no-bundle"]) == 0
    assert "[load]" in (out / "input.toml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.toml"
    bad.write_text(preset_text("seed-L80") + "\n[load]\ntorqe_Nm = 5\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["design", str(bad), "--out", str(tmp_path / "o2"), "--no-bundle"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "load.torqe_Nm: unknown key" in err[0]
    assert not (tmp_path / "o2").exists()
