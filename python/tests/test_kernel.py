"""kernels() and kernel(name): the listing of `solve --list-kernels --json`, and the batched
kernel on numpy columns against `solve --kernel NAME --json` and against its own equations."""

import numpy as np
import pytest

import rollaxis

AXES = {"y": 1, "z": 2}


def test_kernels_list_equals_the_cli(cli_json):
    py = rollaxis.kernels()
    js = cli_json("solve", "--list-kernels")["kernels"]
    assert [{k: v for k, v in e.items() if k not in ("inputs", "outputs")} for e in py] == js
    for e in py:
        assert rollaxis.kernel(e["name"]).inputs == e["inputs"]


@pytest.mark.parametrize("name", ["cond_i_example_ii_n4", "cond_i_odd_mounts_n4"])
def test_kernel_on_one_design_equals_the_cli(name, cli_json):
    k = rollaxis.kernel(name)
    columns = {n: np.array([v]) for n, v in k.inputs_for()}
    out = k(columns)
    js = cli_json("solve", "--kernel", name)
    roots = js["solutions"]
    assert out["n_roots"][0] == len(roots)
    for r, s in enumerate(roots):
        assert out["lambda_rad2_per_s2"][r, 0] == pytest.approx(s["lambda_rad2_per_s2"], rel=1e-12)
        for j, location in enumerate(k.outputs):  # e.g. ry_m2: y of powertrain mount 2
            axis, mount = location[1], int(location.split("_m")[1]) - 1
            expected = s["positions_tra_m"][axis][mount]
            assert out["positions_m"][r, j, 0] == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_batched_columns_equal_design_by_design_calls():
    """The call runs in chunks of 2048 designs (python/src/batch.rs): designs on both sides of
    each chunk boundary, and a NaN in a later chunk, land where they belong."""
    k = rollaxis.kernel("cond_i_example_ii_n4")
    base = dict(k.inputs_for())
    rng = np.random.default_rng(3)
    n = 2 * 2048 + 5  # three chunks, the last not a multiple of any lane width
    columns = {name: v * rng.uniform(0.9, 1.1, n) for name, v in base.items()}
    columns["kzz_m3"][4097] = np.nan
    batch = k(**columns)
    assert batch["non_finite_input"].nonzero()[0].tolist() == [4097]
    for d in (0, 1, 2047, 2048, 4095, 4096, 4097, n - 1):
        one = k({name: c[d : d + 1] for name, c in columns.items()})
        assert np.array_equal(one["lambda_rad2_per_s2"][:, 0], batch["lambda_rad2_per_s2"][:, d])
        assert np.array_equal(one["positions_m"][:, :, 0], batch["positions_m"][:, :, d])
        for key in ("n_roots", "complex_roots", "singular", "non_finite_input"):
            assert one[key][0] == batch[key][d], key


def test_out_reuses_an_earlier_result_in_place():
    k = rollaxis.kernel("cond_i_example_ii_n4")
    rng = np.random.default_rng(5)
    first = {name: v * rng.uniform(0.9, 1.1, 3000) for name, v in k.inputs_for()}
    second = {name: v * rng.uniform(0.9, 1.1, 3000) for name, v in k.inputs_for()}
    out = k(first)
    fresh = k(second)
    again = k(second, out=out)
    assert again is out
    for key, value in fresh.items():
        assert np.array_equal(again[key], value), key


def test_new_outputs_over_a_freed_result_equal_outputs_written_in_place():
    """A later call reuses a freed result's memory (python/src/output_memory.rs): over an
    earlier, larger result, whose bytes fall where the smaller call puts other rows and its
    flags, every output still equals the same call into arrays of the caller's (out=), and a
    result one of whose arrays survives keeps its memory."""
    k = rollaxis.kernel("cond_i_example_ii_n4")
    rng = np.random.default_rng(11)

    def designs(n):
        return {name: v * rng.uniform(0.5, 1.5, n) for name, v in k.inputs_for()}

    small = designs(3000)
    small["kzz_m2"][[0, 2999]] = np.nan
    solved = len(k.outputs)
    garbage = {
        "lambda_rad2_per_s2": np.full((2, 3000), 7.0),
        "positions_m": np.full((2, solved, 3000), 7.0),
        "n_roots": np.full(3000, 9, np.uint8),
        **{key: np.ones(3000, bool) for key in ("complex_roots", "singular", "non_finite_input")},
    }
    expected = k(small, out=garbage)
    survivor = k(designs(5000))["lambda_rad2_per_s2"]
    kept = survivor.copy()
    freed = k(designs(5000))
    address = freed["lambda_rad2_per_s2"].__array_interface__["data"][0]
    del freed
    again = k(small)
    assert again["lambda_rad2_per_s2"].__array_interface__["data"][0] == address
    for key, value in expected.items():
        assert np.array_equal(again[key], value, equal_nan=True), key
    assert np.array_equal(survivor, kept)


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda o, c: o.pop("positions_m"), ["positions_m", "missing"]),
        (lambda o, c: o.update(n_roots=np.zeros(3, np.uint8)), ["n_roots", "shape"]),
        (lambda o, c: o.update(singular=np.zeros(4)), ["singular", "dtype"]),
        (lambda o, c: o.update(singular=o["complex_roots"]), ["singular", "overlaps"]),
    ],
)
def test_bad_out_arrays_are_refused_by_name(mutate, words):
    k = rollaxis.kernel("cond_i_example_ii_n4")
    columns = {name: np.full(4, v) for name, v in k.inputs_for()}
    out = k(columns)
    mutate(out, columns)
    with pytest.raises(ValueError) as raised:
        k(columns, out=out)
    for w in words:
        assert w in str(raised.value)


def test_an_out_array_over_an_input_is_refused():
    k = rollaxis.kernel("cond_i_example_ii_n4")
    columns = {name: np.full(4, v) for name, v in k.inputs_for()}
    out = k(columns)
    shared = np.empty((2, 4))
    shared[0] = columns["kyy_m1"]
    columns["kyy_m1"] = shared[0]
    out["lambda_rad2_per_s2"] = shared
    with pytest.raises(ValueError, match="lambda_rad2_per_s2.*overlaps"):
        k(columns, out=out)


def test_no_designs_give_empty_outputs():
    k = rollaxis.kernel("cond_i_example_ii_n4")
    out = k({name: np.empty(0) for name in k.inputs})
    assert out["lambda_rad2_per_s2"].shape == (2, 0)
    assert out["positions_m"].shape == (2, len(k.outputs), 0)
    assert out["n_roots"].shape == (0,)


def test_a_non_finite_input_is_flagged_not_solved():
    k = rollaxis.kernel("cond_i_example_ii_n4")
    columns = {name: np.full(3, v) for name, v in k.inputs_for()}
    columns["kyy_m1"][1] = np.nan
    out = k(columns)
    assert out["non_finite_input"].tolist() == [False, True, False]
    assert out["n_roots"][1] == 0


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda c: c.pop("kyy_m1"), ["kyy_m1", "missing"]),
        (lambda c: c.update(bogus=np.ones(2)), ["bogus"]),
        (lambda c: c.update(kyy_m1=np.ones(3)), ["kyy_m1", "3"]),
        (lambda c: c.update(kyy_m1=np.ones(2, dtype=np.int64)), ["kyy_m1", "float64"]),
        (lambda c: c.update(kyy_m1=np.ones(4)[::2]), ["kyy_m1", "contiguous"]),
    ],
)
def test_bad_columns_are_refused_by_name(mutate, words):
    k = rollaxis.kernel("cond_i_example_ii_n4")
    columns = {name: np.full(2, v) for name, v in k.inputs_for()}
    mutate(columns)
    with pytest.raises(ValueError) as raised:
        k(columns)
    for w in words:
        assert w in str(raised.value)


def test_unknown_kernel():
    with pytest.raises(ValueError, match="no_such"):
        rollaxis.kernel("no_such")


def test_kernel_agrees_with_a_numpy_solve_of_the_model():
    """An independent path: condition (i) written in numpy from the model's force and moment
    balance (python/examples/numpy_condition_i.py), on 2000 perturbed designs."""
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).parents[1] / "examples" / "numpy_condition_i.py"
    spec = importlib.util.spec_from_file_location("numpy_condition_i", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    k = rollaxis.kernel("cond_i_example_ii_n4")
    rng = np.random.default_rng(11)
    columns = {name: v * rng.uniform(0.9, 1.1, 2000) for name, v in k.inputs_for()}
    out = k(columns)
    roots, r0, r1 = module.numpy_solve(columns)
    both = out["n_roots"] == 2
    assert both.mean() > 0.9
    assert np.allclose(roots[:, both], out["lambda_rad2_per_s2"][:, both], rtol=1e-9, atol=0)
    # Locations r(λ) = r0 + λ r1 at the kernel's roots; outputs are ry_m2, ry_m4, rz_m2, rz_m4.
    for r in range(2):
        lam = out["lambda_rad2_per_s2"][r, both]
        expected = r0[both] + lam[:, None] * r1[both]
        assert np.allclose(out["positions_m"][r][:, both].T, expected, rtol=1e-8, atol=1e-12)
