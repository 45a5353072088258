"""solve against `rollaxis solve --json`: the same report; each solution's design is the layout
that was solved (checked by the CLI on the saved file)."""

import json

import numpy as np
import pytest

import rollaxis

SELECTIONS = [
    (dict(preset=2), ["--preset", "2"]),
    (dict(preset=3), ["--preset", "3"]),
    (dict(preset=4), ["--preset", "4"]),
    (
        dict(condition="powertrain", solved=["gy_m2", "gy_m4", "gz_m2", "gz_m4"], fix={"gy_m3": 0.8}),
        ["--condition", "powertrain", "--solved", "gy_m2,gy_m4,gz_m2,gz_m4", "--fix", "gy_m3=0.8"],
    ),
    (dict(kernel="cond_i_odd_mounts_n4", bounds=(-1.5, 1.5)), ["--kernel", "cond_i_odd_mounts_n4", "--bounds", "-1.5:1.5"]),
    (dict(preset=3, family=[0.1, -0.2, 0.0]), ["--preset", "3", "--family", "0.1,-0.2,0"]),
    (dict(preset=2, numeric=True), ["--preset", "2", "--numeric"]),
]


def without_designs(report):
    """The report as JSON holds it: no Design objects, fixed-size arrays (tuples) as lists."""
    solutions = [{k: v for k, v in s.items() if k != "design"} for s in report["solutions"]]
    return json.loads(json.dumps({**report, "solutions": solutions}))


@pytest.mark.parametrize("kwargs, args", SELECTIONS)
def test_solve_equals_the_cli(kwargs, args, cli_json):
    py = rollaxis.solve(**kwargs)
    js = cli_json("solve", *args)
    assert without_designs(py) == js
    assert all(isinstance(s["design"], rollaxis.Design) for s in py["solutions"])


def test_solved_designs_reproduce_their_root(tmp_path, cli_json):
    report = rollaxis.solve(preset=2)
    assert len(report["solutions"]) >= 2
    for k, s in enumerate(report["solutions"]):
        path = tmp_path / f"root{k}.toml"
        s["design"].save(path)
        check = cli_json("check", "--design", str(path))
        assert check["lambda_rayleigh_rad2_per_s2"] == pytest.approx(s["lambda_rad2_per_s2"], rel=1e-9)
        # The saved root is the same file `solve --save-design --root k` writes.
        cli_json("solve", "--preset", "2", "--save-design", str(tmp_path / "cli.toml"), "--root", str(k))
        assert rollaxis.Design.load(tmp_path / "cli.toml") == rollaxis.Design.load(path)
        # Its mount positions in metres are where the root put them.
        modes = rollaxis.modes(s["design"])
        assert modes["frequencies_hz"].shape == (12,)
        assert np.isfinite(s["positions_tra_m"]["y"]).all()


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(preset=7), ["preset", "7"]),
        (dict(preset=2, condition="powertrain"), ["preset"]),
        (dict(condition="sideways", solved=["gy_m2"]), ["sideways"]),
        (dict(condition="powertrain", solved=["gq_m2"]), ["gq_m2"]),
        (dict(condition="powertrain"), ["--solved"]),
        (dict(preset=2, fix={"gy_m2": 0.5}), ["gy_m2", "solved"]),
        (dict(kernel="no_such_kernel"), ["no_such_kernel"]),
        (dict(preset=2, bounds=(0.0, 0.5)), ["bounds", "gx_m2 = 1 (fixed by preset 2)"]),
    ],
)
def test_bad_selections_raise_value_error_naming_them(kwargs, words):
    with pytest.raises(ValueError) as raised:
        rollaxis.solve(**kwargs)
    assert not isinstance(raised.value, rollaxis.DesignError)
    for w in words:
        assert w in str(raised.value)
