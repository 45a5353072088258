"""Design: the embedded default, files and text, the round trip through to_toml, and errors that
name the field, as the CLI's do."""

import pytest
import tomllib

import rollaxis

EVERY_FIELD = """
name = "every field"
y_axis = "minimal-rotation"
r_g1_g2_tra_m = [-0.17, 0.05, -0.55]

[powertrain]
mass_kg = 73.2
inertia_kg_m2 = [[1.94, -0.129, -0.415], [-0.129, 3.43, 0.073], [-0.415, 0.073, 3.39]]

[frame]
mass_kg = 23.9
inertia_kg_m2 = [[3.65, 0.0, 0.027], [0.0, 0.678, 0.0], [0.027, 0.0, 4.24]]

[damping]
mu1_per_s = 0.002
mu2_s = 0.0005
loss_factor = 0.05

[[powertrain_mounts]]
stiffness_n_per_m = [336e3, 336e3, 840e3]
orientation = { kind = "euler-tra", phi_deg = [12.5, -3.0, 7.0] }
r_g1_tra_m = [-0.3, -0.2, -0.25]
r_g2_inertial_m = [-0.15, -0.25, 0.27]

[[powertrain_mounts]]
stiffness_n_per_m = [336e3, 336e3, 840e3]
orientation = { kind = "mounting-plane", phi_x_deg = -30.0 }
r_g1_inertial_m = [-0.316, 0.197, -0.282]

[[powertrain_mounts]]
stiffness_n_per_m = [300e3, 350e3, 800e3]
orientation = { kind = "inertial" }
r_g2_tra_m = [0.45, -0.25, 0.27]

[[frame_mounts]]
stiffness_n_per_m = [672e3, 672e3, 1680e3]
orientation = { kind = "inertial" }
r_g2_inertial_m = [-0.283, -0.673, -0.100]

[[frame_mounts]]
stiffness_n_per_m = [672e3, 672e3, 1680e3]
orientation = { kind = "mounting-plane", phi_x_deg = 10.0 }
r_g2_tra_m = [0.283, 0.673, -0.100]

[[suspension]]
stiffness_n_per_m = [1e5, 1e5, 30e3]
damping_n_s_per_m = [0.0, 0.0, 1.5e3]
r_g2_inertial_m = [1.3, -0.75, -0.2]
"""


def same_values(a, b, path=""):
    """Equal trees; floats to round-off (angles pass through radians and back)."""
    assert type(a) is type(b) or {type(a), type(b)} <= {int, float}, path
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            same_values(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_values(x, y, f"{path}[{i}]")
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        assert a == pytest.approx(b, rel=1e-15, abs=1e-15), path
    else:
        assert a == b, path


def test_round_trip_keeps_every_field():
    design = rollaxis.Design.from_toml(EVERY_FIELD)
    text = design.to_toml()
    same_values(tomllib.loads(text), tomllib.loads(EVERY_FIELD))
    again = rollaxis.Design.from_toml(text)
    assert again.name == "every field"
    # Written once more, nothing moves: the file is a fixed point of load → to_toml.
    assert again.to_toml() == rollaxis.Design.from_toml(again.to_toml()).to_toml()


def test_default_load_and_save(tmp_path):
    default = rollaxis.Design.default()
    path = tmp_path / "d.toml"
    default.save(path)
    loaded = rollaxis.Design.load(path)
    assert loaded.name == default.name == "Example I (baseline, Table 1)"
    assert rollaxis.Design.load(str(path)) == loaded
    same_values(tomllib.loads(loaded.to_toml()), tomllib.loads(default.to_toml()))


def test_every_command_accepts_a_written_design(tmp_path, cli_json):
    path = tmp_path / "every.toml"
    rollaxis.Design.from_toml(EVERY_FIELD).save(path)
    for command in ("design", "modes", "check"):
        cli_json(command, "--design", str(path))


@pytest.mark.parametrize(
    "edit, field",
    [
        (("mass_kg = 73.2", "mass_kg = -1.0"), "powertrain.mass_kg"),
        (("mu2_s = 0.0005", "mu2_s = -1.0"), "damping.mu2_s"),
        (("phi_x_deg = -30.0", "phi_x_deg = nan"), "powertrain_mounts[1].orientation.phi_x_deg"),
        (("[1e5, 1e5, 30e3]", "[0.0, 0.0, 0.0]"), "suspension[0].stiffness_n_per_m"),
        (("mu1_per_s = 0.002", "mu1_per_s = 0.002\nbogus = 1"), "bogus"),
    ],
)
def test_design_errors_name_the_field_as_the_cli_does(edit, field, tmp_path, cli_refused):
    text = EVERY_FIELD.replace(*edit)
    with pytest.raises(rollaxis.DesignError) as raised:
        rollaxis.Design.from_toml(text, origin="bad.toml")
    assert isinstance(raised.value, ValueError)
    assert field in str(raised.value)
    (tmp_path / "bad.toml").write_text(text)
    assert str(raised.value) in cli_refused("check", "--design", "bad.toml", cwd=tmp_path)


def test_missing_file_and_syntax_errors(tmp_path):
    with pytest.raises(rollaxis.DesignError, match="cannot read") as raised:
        rollaxis.Design.load(tmp_path / "absent.toml")
    # Named as the argument, not as the CLI's flags.
    assert str(raised.value).startswith("path ") and "--design" not in str(raised.value)
    with pytest.raises(rollaxis.DesignError, match="path .*not a regular file"):
        rollaxis.Design.load(tmp_path)
    with pytest.raises(rollaxis.DesignError, match="<text>"):
        rollaxis.Design.from_toml("name = ")
