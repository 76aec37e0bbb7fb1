"""results.json is a lossless exchange format: dict -> DesignResult -> dict gives the same dict,
and a result read back drives the same table and the same CS geometry as the fresh design."""

import json
import re

import jsonschema
import numpy as np
import pytest

from strainwave import load_preset
from strainwave.io.canonical import params_to_dict
from strainwave.io.config import params_from_dict, preset_names
from strainwave.io.results import (
    dumps_result,
    loads_result,
    result_from_dict,
    result_to_dict,
    results_schema,
)

FAST = [n for n in preset_names() if not n.startswith("dcta")]


def _roundtrip(r):
    d = json.loads(dumps_result(r))
    back = result_from_dict(d)
    assert json.loads(dumps_result(back)) == d
    return d, back


@pytest.mark.parametrize("name", preset_names())
def test_params_to_dict_is_the_inverse_of_the_loader(name):
    p = load_preset(name)
    d = params_to_dict(p)
    assert params_from_dict(json.loads(json.dumps(d))) == p  # bit for bit, through JSON
    assert d["gear"]["module_mm"] == p.gear.module


@pytest.mark.parametrize("name", FAST)
def test_results_round_trip(name, preset_result):
    r = preset_result(name)
    d, back = _roundtrip(r)
    jsonschema.validate(d, results_schema())
    assert back.params == r.params
    from strainwave.cli import _table

    # the table printed from the file agrees with the fresh one to one unit of its last digit
    # (results.json keeps 1e-6 deg / 1e-4 um, and a value rounded twice may differ by one unit)
    num = re.compile(r"-?\d+\.\d+|-?\d+")
    a, b = _table(back).splitlines(), _table(r).splitlines()
    assert len(a) == len(b)
    for la, lb in zip(a, b, strict=True):
        assert num.sub("#", la).split() == num.sub("#", lb).split()
        for x, y in zip(num.findall(la), num.findall(lb), strict=True):
            unit = 10.0 ** -len(y.split(".")[1]) if "." in y else 0
            assert abs(float(x) - float(y)) <= unit * 1.01, (la, lb)
    # the rebuilt CS profile is the designed one (involute: from theta2 and the radii); theta2
    # is stored to 1e-6 deg, i.e. 0.9 nm of flank position at r2 = 50.5 mm
    s, b = r.section(1), back.section(1)
    radii = np.linspace(s.profile.tip_radius, s.profile.root_radius, 7)
    for side in (1, -1):
        assert (
            np.max(np.abs(b.profile.half_angle(radii, side) - s.profile.half_angle(radii, side)))
            * 52
            < 1e-6
        )
    # the neutral curves are rebuilt exactly
    phi = np.linspace(-1.5, 1.5, 11)
    assert np.array_equal(back.curves[4].frame(phi).radius, r.curves[4].frame(phi).radius)
    # what the file does not carry is empty, not invented
    assert back.section(1).flanks[1].backlash.size == 0 and back.section(1).envelope == {}


@pytest.mark.slow
def test_dcta_results_round_trip(dcta):
    d, back = _roundtrip(dcta)
    s, b = dcta.section(2), back.section(2)
    radii = np.linspace(s.profile.tip_radius, s.profile.root_radius, 50)
    dev = np.abs(b.profile.half_angle(radii, 1) - s.profile.half_angle(radii, 1)) * radii
    assert dev.max() < 1e-9  # mm: the nodes carry 15 significant digits


def test_loads_result_rejects_other_schema_versions(seed80):
    d = result_to_dict(seed80)
    d["schema_version"] = 99
    with pytest.raises(ValueError, match="schema_version 99"):
        loads_result(json.dumps(d))
