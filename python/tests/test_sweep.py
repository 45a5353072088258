"""sweep against `rollaxis sweep --out FILE.parquet`: the same table, and the file opening in
polars, pandas (pyarrow) and duckdb with the same rows."""

import duckdb
import numpy as np
import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import rollaxis

VARY = {"gz_m3": (0.6, 1.2, 7), "gy_m3": "0.5:1.0:9"}
ARGS = ["--vary", "gz_m3=0.6:1.2:7", "--vary", "gy_m3=0.5:1.0:9"]


def cli_table(cli, tmp_path, *args):
    path = tmp_path / "s.parquet"
    cli("sweep", *args, "--out", str(path))
    return path, pq.read_table(path)


def same_rows(a: pa.Table, b: pa.Table):
    assert a.schema.remove_metadata() == b.schema.remove_metadata()
    assert a.to_pydict() == b.to_pydict()


@pytest.mark.parametrize(
    "kwargs, args",
    [
        (dict(preset=2), ["--preset", "2"]),
        (dict(preset=2, score=True, bounds=(-0.45, 0.45)), ["--preset", "2", "--score", "--bounds", "-0.45:0.45"]),
        (dict(kernel="cond_i_example_ii_n4"), ["--kernel", "cond_i_example_ii_n4"]),
        (dict(preset=2, numeric=True), ["--preset", "2", "--numeric"]),
    ],
)
def test_sweep_equals_the_parquet_file(kwargs, args, cli, tmp_path):
    table = rollaxis.sweep(VARY, **kwargs)
    path, file = cli_table(cli, tmp_path, *args, *ARGS)
    assert table.column_names[1:3] == ["gz_m3", "gy_m3"]
    same_rows(table, file)
    meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
    # The file's key-value metadata (pyarrow's schema.metadata is the stored Arrow schema's).
    file_meta = {k.decode(): v.decode() for k, v in pq.read_metadata(path).metadata.items()}
    for key in ("rollaxis.kernel", "rollaxis.design_hash", "rollaxis.design_name", "rollaxis.sampling"):
        assert meta[key] == file_meta[key], key
    assert meta["rollaxis.command_line"].startswith("rollaxis.sweep(")


def test_sampled_sweeps_and_top_equal_the_cli(cli, cli_json, tmp_path):
    vary = {"gy_m3": (0.5, 1.0), "gz_m3": (0.6, 1.2)}
    args = ["--preset", "2", "--vary", "gy_m3=0.5:1.0", "--vary", "gz_m3=0.6:1.2", "--lhs", "3000", "--seed", "5"]
    table = rollaxis.sweep(vary, preset=2, lhs=3000, seed=5)
    _, file = cli_table(cli, tmp_path, *args)
    same_rows(table, file)
    top = rollaxis.sweep(vary, preset=2, lhs=3000, seed=5, top=10, score=True, by="score")
    report = cli_json("sweep", *args, "--top", "10", "--by", "score")
    assert top.column("design").to_pylist() == [r["design"] for r in report["top"]]
    assert top.column("root").to_pylist() == [r["root"] for r in report["top"]]
    assert top.column("roll_energy_fraction").to_pylist() == [r["roll_energy_fraction"] for r in report["top"]]


def test_a_design_of_ones_own(cli, tmp_path):
    path = tmp_path / "d.toml"
    text = rollaxis.Design.default().to_toml().replace("336000.0, 336000.0, 840000.0", "336000.0, 336000.0, 900000.0", 1)
    path.write_text(text)
    design = rollaxis.Design.load(path)
    table = rollaxis.sweep({"gy_m3": (0.5, 1.0, 5)}, design=design, kernel="cond_i_example_ii_n4")
    _, file = cli_table(cli, tmp_path, "--design", str(path), "--kernel", "cond_i_example_ii_n4", "--vary", "gy_m3=0.5:1.0:5")
    same_rows(table, file)


def test_the_file_reads_alike_in_polars_pandas_and_duckdb(cli, tmp_path):
    path, arrow = cli_table(cli, tmp_path, "--preset", "2", "--score", *ARGS)
    expected = arrow.to_pandas()
    polars = pl.read_parquet(path).to_pandas()
    pandas = pd.read_parquet(path, engine="pyarrow")
    duck = duckdb.sql(f"SELECT * FROM read_parquet('{path}')").df()
    assert len(expected) == arrow.num_rows > 0
    for frame in (polars, pandas, duck):
        assert list(frame.columns) == arrow.column_names
        assert len(frame) == len(expected)
        for name in arrow.column_names:
            a, b = expected[name].to_numpy(), frame[name].to_numpy()
            if a.dtype.kind == "f" or b.dtype.kind == "f":
                assert np.array_equal(a.astype(float), b.astype(float), equal_nan=True), name
            else:
                assert [None if pd.isna(x) else x for x in a] == [None if pd.isna(x) else x for x in b], name


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(vary={"gy_m2": (0.5, 1.0, 3)}, preset=2), ["gy_m2"]),
        (dict(vary={"gy_m3": (1.0, 0.5, 3)}, preset=2), ["gy_m3"]),
        (dict(vary={"gy_m3": (0.5, 1.0)}, preset=2), ["gy_m3", "count"]),
        (dict(vary={"gy_m3": (0.5, 1.0, 3)}), ["kernel"]),
        (dict(vary={"gy_m3": (0.5, 1.0, 3)}, preset=2, by="speed"), ["speed"]),
        (dict(vary={"gy_m3": [1, 2, 3, 4]}, preset=2), ["gy_m3"]),
    ],
)
def test_bad_sweeps_raise_value_error_naming_the_input(kwargs, words):
    with pytest.raises(ValueError) as raised:
        rollaxis.sweep(**kwargs)
    for w in words:
        assert w in str(raised.value)


STIFFNESSES = ["ky_m2_n_per_m", "kz_m2_n_per_m", "ky_m4_n_per_m", "kz_m4_n_per_m"]


@pytest.fixture
def decoupled(cli, tmp_path):
    """Example II's lowest root as a design file (Table 1's stiffnesses on a decoupled layout)."""
    path = tmp_path / "ex2.toml"
    cli("solve", "--preset", "2", "--save-design", str(path))
    return path


@pytest.mark.parametrize(
    "kwargs, args",
    [
        (dict(condition="powertrain", solved=STIFFNESSES), ["--condition", "powertrain", "--solved", ",".join(STIFFNESSES)]),
        (
            dict(condition="powertrain", solved=STIFFNESSES, numeric=True),
            ["--condition", "powertrain", "--solved", ",".join(STIFFNESSES), "--numeric"],
        ),
        (
            dict(condition="powertrain", solved=["gy_m2", "gz_m2"] + STIFFNESSES[2:], fix={"gy_m3": 0.7}),
            ["--condition", "powertrain", "--solved", "gy_m2,gz_m2," + ",".join(STIFFNESSES[2:]), "--fix", "gy_m3=0.7"],
        ),
        (
            dict(kernel="cond_i_example_ii_n4", fix={"gy_m3": 0.7}, bounds=[(-0.45, 0.45), {"gy_m2": "-1:1"}]),
            ["--kernel", "cond_i_example_ii_n4", "--fix", "gy_m3=0.7", "--bounds", "-0.45:0.45", "--bounds", "gy_m2=-1:1"],
        ),
    ],
)
def test_a_selection_sweep_equals_the_parquet_file(kwargs, args, cli, tmp_path, decoupled):
    vary = {"gz_m3": (0.7, 1.2, 6)}
    table = rollaxis.sweep(vary, design=rollaxis.Design.load(decoupled), **kwargs)
    _, file = cli_table(cli, tmp_path, "--design", str(decoupled), *args, "--vary", "gz_m3=0.7:1.2:6")
    same_rows(table, file)
    assert table.num_rows > 0
    solved = kwargs.get("solved")
    if solved:
        # Every solved value is a column, stiffnesses in N/m (Table 1's are of order 1e5).
        assert table.column_names[6 : 6 + len(solved)] == solved
    meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
    assert ("numeric" == meta["rollaxis.kernel"]) == kwargs.get("numeric", False), meta


def test_named_bounds_judge_a_solved_stiffness(tmp_path, decoupled):
    design = rollaxis.Design.load(decoupled)
    selection = dict(condition="powertrain", solved=STIFFNESSES)
    vary = {"gz_m3": (0.7, 1.2, 6)}
    free = rollaxis.sweep(vary, design=design, **selection).to_pylist()
    kz = [r["kz_m4_n_per_m"] for r in free if r["status"] == "roots"]
    assert len(kz) >= 2 and min(kz) < max(kz)
    lo, hi = min(kz), (min(kz) + max(kz)) / 2
    forms = [{"kz_m4_n_per_m": (lo, hi)}, f"kz_m4_n_per_m={lo!r}:{hi!r}", [{"kz_m4_n_per_m": f"{lo!r}:{hi!r}"}]]
    tables = [rollaxis.sweep(vary, design=design, bounds=b, **selection) for b in forms]
    for t in tables[1:]:
        same_rows(t, tables[0])
    for row in tables[0].to_pylist():
        if row["status"] == "roots":
            assert row["in_bounds"] == (lo <= row["kz_m4_n_per_m"] <= hi), row


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(condition="powertrain"), ["solved", "condition"]),
        (dict(solved=STIFFNESSES), ["solved", "condition"]),
        (dict(kernel="cond_i_example_ii_n4", condition="powertrain", solved=["gy_m2"]), ["condition", "kernel"]),
        (dict(preset=2, condition="powertrain", solved=["gy_m2"]), ["condition", "preset"]),
        (dict(preset=2, fix={"gy_m3": 0.7}), ["fix", "preset"]),
        (dict(condition="roll", solved=["gy_m2"]), ["condition", "roll"]),
        (dict(condition="powertrain", solved=["gq_m2"]), ["solved", "gq_m2"]),
        (dict(kernel="cond_i_example_ii_n4", fix={"gq_m3": 0.7}), ["fix", "gq_m3"]),
        (dict(preset=2, bounds=[1, 2, 3]), ["bounds"]),
        (dict(preset=2, bounds={"gy_m2": (1.0,)}), ["bounds"]),
    ],
)
def test_bad_selections_raise_value_error_naming_the_argument(kwargs, words):
    with pytest.raises(ValueError) as raised:
        rollaxis.sweep({"gz_m3": (0.7, 1.2, 3)}, **kwargs)
    for w in words:
        assert w in str(raised.value), str(raised.value)


@pytest.mark.parametrize(
    "bounds, args",
    [
        ({"kz_m3_n_per_m": (1.0, 2.0)}, ["--bounds", "kz_m3_n_per_m=1:2"]),
        ([(-1, 1), "-2:2"], ["--bounds", "-1:1", "--bounds", "-2:2"]),
        ((1.0, -1.0), ["--bounds", "1:-1"]),
        ("kz_m4_n_per_m=1:x", ["--bounds", "kz_m4_n_per_m=1:x"]),
    ],
)
def test_bad_bounds_are_refused_as_the_cli_refuses_them(bounds, args, cli_refused, tmp_path, decoupled):
    selection = ["--condition", "powertrain", "--solved", ",".join(STIFFNESSES)]
    with pytest.raises(ValueError) as raised:
        rollaxis.sweep(
            {"gz_m3": (0.7, 1.2, 3)},
            design=rollaxis.Design.load(decoupled),
            condition="powertrain",
            solved=STIFFNESSES,
            bounds=bounds,
        )
    message = str(raised.value)
    assert "--bounds" in message
    stderr = cli_refused("sweep", "--design", str(decoupled), *selection, "--vary", "gz_m3=0.7:1.2:3", *args)
    assert message in stderr, (message, stderr)
