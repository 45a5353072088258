"""modes and frf against `rollaxis modes --json` and `rollaxis frf --out` on the same designs:
the same numbers, not only the same shapes."""

import csv

import numpy as np
import pytest

import rollaxis

from test_design import EVERY_FIELD


@pytest.fixture(params=["default", "every"])
def design(request, tmp_path):
    if request.param == "default":
        return None, []
    path = tmp_path / "every.toml"
    rollaxis.Design.from_toml(EVERY_FIELD).save(path)
    return rollaxis.Design.load(path), ["--design", str(path)]


def same_modal(py, js):
    assert np.array_equal(py["frequencies_hz"], js["frequencies_hz"])
    assert py["tra_roll_mode"] == js["tra_roll_mode"]
    for i, mode in enumerate(js["modes"]):
        assert py["eigenvalues_rad2_per_s2"][i] == mode["eigenvalue_rad2_per_s2"]
        assert list(mode["energy_distribution_percent"]) == py["dof"]
        assert np.array_equal(py["energy_distribution_percent"][i], list(mode["energy_distribution_percent"].values()))
        assert np.array_equal(py["shapes"][i], mode["shape"])
        assert py["dominant_dof"][i] == mode["dominant_dof"]


def test_modes_equal_the_cli(design, cli_json):
    d, args = design
    py = rollaxis.modes(d)
    js = cli_json("modes", *args)
    assert py["design"] == js["design"]
    assert py["frequencies_hz"].shape == (12,)
    assert py["energy_distribution_percent"].shape == (12, 12)
    assert py["shapes"].shape == (12, 12)
    # Each mode's kinetic energy shares add up to 100 %.
    assert np.allclose(py["energy_distribution_percent"].sum(axis=1), 100.0, rtol=1e-12)
    same_modal(py, js)
    for name in ("powertrain_on_rigid_frame", "frame_with_powertrain_blocked"):
        assert py["subsystems"][name]["frequencies_hz"].shape == (6,)
        same_modal(py["subsystems"][name], js["subsystems"][name])


def test_frf_equals_the_cli_csv(design, cli, tmp_path):
    d, args = design
    grid = dict(f_min_hz=1.0, f_max_hz=60.0, points=119, torque_n_m=40.0)
    py = rollaxis.frf(d, **grid)
    cli("frf", *args, "--f-min-hz", "1", "--f-max-hz", "60", "--points", "119",
        "--torque-n-m", "40", "--out", str(tmp_path / "f.csv"))
    with open(tmp_path / "f.csv") as f:
        rows = list(csv.DictReader(f))
    assert py["response"].shape == (119, 6) and py["response"].dtype == np.complex128
    assert np.array_equal(py["frequency_hz"], [float(r["frequency_hz"]) for r in rows])
    units = ["m", "m", "m", "rad", "rad", "rad"]
    for k, (dof, unit) in enumerate(zip(py["dof"], units)):
        re = [float(r[f"{dof}_re_{unit}"]) for r in rows]
        im = [float(r[f"{dof}_im_{unit}"]) for r in rows]
        assert np.array_equal(py["response"][:, k].real, re), dof
        assert np.array_equal(py["response"][:, k].imag, im), dof


def test_frf_is_linear_in_the_torque():
    one = rollaxis.frf(points=51, f_min_hz=1.0)
    ten = rollaxis.frf(points=51, f_min_hz=1.0, torque_n_m=10.0)
    assert np.allclose(ten["response"], 10.0 * one["response"], rtol=1e-12, atol=0)


@pytest.mark.parametrize(
    "kwargs, flag",
    [
        (dict(points=1), "points"),
        (dict(f_min_hz=-1.0), "f_min_hz"),
        (dict(f_min_hz=50.0, f_max_hz=10.0), "--f-max-hz"),
        (dict(torque_n_m=0.0), "torque_n_m"),
        (dict(f_max_hz=float("nan")), "f_max_hz"),
    ],
)
def test_frf_refuses_bad_grids_by_name(kwargs, flag):
    with pytest.raises(ValueError, match=flag):
        rollaxis.frf(**kwargs)
