//! `kernels()` and `kernel(name)`: the generated closed-form kernels on numpy columns, the
//! batched structure-of-arrays entry point running with the GIL released.

use numpy::ndarray::{ArrayView1, ArrayView2, ArrayView3};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rollaxis::kernels::{BatchFn, KERNELS, KernelInfo};
use rollaxis::report::solve;

use crate::batch;
use crate::design::Design;
use crate::errors::report_error;
use crate::output_memory::{self, OutputMemory};

/// Every generated kernel: `name`, `condition`, `frame_condition`, `equations`, `mounts`, `solved`
/// (γ names), `rank`, `nullity` as `rollaxis solve --list-kernels --json`, plus `inputs` (the
/// column names a `Kernel` takes) and `outputs` (the solved locations in metres, Γ_TRA).
#[pyfunction]
pub fn kernels<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let listing = solve::list_kernels();
    let list = PyList::empty(py);
    for (entry, info) in listing.kernels.iter().zip(KERNELS) {
        let d = pythonize::pythonize(py, entry)
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .cast_into::<PyDict>()?;
        d.set_item("inputs", info.inputs.to_vec())?;
        d.set_item("outputs", info.solved.to_vec())?;
        list.append(d)?;
    }
    Ok(list)
}

/// The kernel called `name` as a callable on numpy columns (see `Kernel`).
#[pyfunction]
pub fn kernel(name: &str) -> PyResult<Kernel> {
    rollaxis::kernels::find(name)
        .map(|info| Kernel { info })
        .ok_or_else(|| {
            let names: Vec<&str> = KERNELS.iter().map(|k| k.name).collect();
            PyValueError::new_err(format!(
                "kernel: `{name}` is not a generated kernel (available: {})",
                names.join(", ")
            ))
        })
}

/// A generated closed-form kernel. Call it with one 1-D float64 array per name in `inputs`
/// (keyword arguments or one dict), all of the same length n, in SI units (stiffness entries of
/// K_mi in Γ_TRA in N/m, positions in m, inertia entries in kg·m²).
///
/// Returns a dict of numpy arrays: `lambda_rad2_per_s2` (2, n): λ_TRA of root r of design d at
/// [r, d], ascending, 0 where the root does not exist; `positions_m` (2, len(outputs), n): the
/// solved locations in metres (Γ_TRA, in the order of `outputs`); `n_roots` (n,) uint8 (real
/// roots, 0–2); `complex_roots`, `singular`, `non_finite_input` (n,) bool. The designs run in
/// chunks on every core (RAYON_NUM_THREADS sets how many) with the GIL released.
///
/// New outputs share one block of memory (their `base`); once Python has freed a result, its
/// block is kept (the last two, at most 1 GiB) and reused by a later call, so a loop over
/// batches does not wait for the operating system to map and zero new pages.
///
/// `out=`: the dict an earlier call returned for as many designs; its arrays are overwritten in
/// place and it is returned (no new memory on repeated calls over batches of designs).
#[pyclass(module = "rollaxis", frozen)]
pub struct Kernel {
    info: &'static KernelInfo,
}

/// The arrays a call writes: new ones, or those of an earlier result (`out=`).
struct Outputs<'py> {
    lambda: Bound<'py, PyArray2<f64>>,
    positions: Bound<'py, PyArray3<f64>>,
    n_roots: Bound<'py, PyArray1<u8>>,
    /// complex_roots, singular, non_finite_input.
    flags: [Bound<'py, PyArray1<bool>>; 3],
}

const FLAGS: [&str; 3] = ["complex_roots", "singular", "non_finite_input"];

/// `out[key]` as an array of type `A` with `shape`, or a `ValueError` naming the key.
fn output_array<'py, A: pyo3::type_object::PyTypeCheck>(
    out: &Bound<'py, PyDict>,
    key: &str,
    shape: &[usize],
) -> PyResult<Bound<'py, A>>
where
    Bound<'py, A>: PyUntypedArrayMethods<'py>,
{
    let wrong = |why: String| PyValueError::new_err(format!("out[`{key}`]: {why}"));
    let item = out
        .get_item(key)?
        .ok_or_else(|| wrong("missing (pass the dict an earlier call returned)".into()))?;
    let array = item
        .cast_into::<A>()
        .map_err(|_| wrong("not a numpy array of the result's dtype".into()))?;
    if array.shape() != shape || !array.is_c_contiguous() {
        return Err(wrong(format!(
            "expected a C-contiguous array of shape {shape:?}, got shape {:?}",
            array.shape()
        )));
    }
    Ok(array)
}

/// The error of an `out=` array that overlaps an input column or another output (numpy's
/// borrow checker found it).
fn overlap(key: &'static str) -> impl Fn(numpy::BorrowError) -> PyErr {
    move |_| {
        PyValueError::new_err(format!(
            "out[`{key}`]: overlaps an input column or another output"
        ))
    }
}

impl<'py> Outputs<'py> {
    /// Runs `batch` into new arrays: one allocation (output_memory: no huge-page request, no
    /// zero fill, recycled from freed results) written by the worker threads with the GIL
    /// released, then handed to numpy with an `OutputMemory` as every array's base.
    fn new(
        py: Python<'py>,
        batch: BatchFn,
        columns: &[&[f64]],
        n: usize,
        solved: usize,
    ) -> PyResult<Self> {
        let floats = (2 + 2 * solved) * n;
        // n_roots and the three flags: four bytes a design, after the float rows.
        let mut words = output_memory::take(floats + (4 * n).div_ceil(size_of::<f64>()));
        let (float_rows, bytes) = words.split_at_mut(floats);
        let (lambda, positions) = float_rows.split_at_mut(2 * n);
        // SAFETY: the words after the float rows, seen as bytes (any bit pattern is a valid
        // u8, and u8 has alignment 1); the borrow of `words` is split, so nothing aliases.
        let bytes = unsafe {
            std::slice::from_raw_parts_mut(bytes.as_mut_ptr().cast::<u8>(), size_of_val(bytes))
        };
        let (n_roots, bytes) = bytes.split_at_mut(n);
        let (complex_roots, bytes) = bytes.split_at_mut(n);
        let (singular, bytes) = bytes.split_at_mut(n);
        let non_finite_input = &mut bytes[..n];
        let rows = batch::Rows {
            lambda,
            positions,
            n_roots,
            complex_roots,
            singular,
            non_finite_input,
        };
        py.detach(|| batch::run(batch, columns, n, rows))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let base = words.as_ptr();
        // Moving the Vec into its owner leaves its heap block (what `base` points to) in place.
        let owner = Bound::new(py, OutputMemory::new(words))?.into_any();
        // SAFETY: every view lies inside the owner's block (lengths as split above), which is
        // neither freed nor resized while `owner`, the base of each array, lives; every entry
        // was written by batch::run, the flags as 0 or 1 (valid bools).
        unsafe {
            let bytes = base.add(floats).cast::<u8>();
            let flag = |i: usize| {
                let view = ArrayView1::from_shape_ptr(n, bytes.add((1 + i) * n).cast::<bool>());
                PyArray1::borrow_from_array(&view, owner.clone())
            };
            Ok(Self {
                lambda: PyArray2::borrow_from_array(
                    &ArrayView2::from_shape_ptr([2, n], base),
                    owner.clone(),
                ),
                positions: PyArray3::borrow_from_array(
                    &ArrayView3::from_shape_ptr([2, solved, n], base.add(2 * n)),
                    owner.clone(),
                ),
                n_roots: PyArray1::borrow_from_array(
                    &ArrayView1::from_shape_ptr(n, bytes),
                    owner.clone(),
                ),
                flags: [flag(0), flag(1), flag(2)],
            })
        }
    }

    /// The arrays of an earlier result for the same number of designs, overwritten in place:
    /// no new memory for the operating system to zero on a repeated call.
    fn given(out: &Bound<'py, PyDict>, n: usize, solved: usize) -> PyResult<Self> {
        let [c, s, f] = FLAGS;
        Ok(Self {
            lambda: output_array(out, "lambda_rad2_per_s2", &[2, n])?,
            positions: output_array(out, "positions_m", &[2, solved, n])?,
            n_roots: output_array(out, "n_roots", &[n])?,
            flags: [
                output_array(out, c, &[n])?,
                output_array(out, s, &[n])?,
                output_array(out, f, &[n])?,
            ],
        })
    }

    /// Runs `batch` into these (given) arrays with the GIL released.
    fn run_into(
        &self,
        py: Python<'py>,
        batch: BatchFn,
        columns: &[&[f64]],
        n: usize,
    ) -> PyResult<()> {
        // Safe views: numpy's borrow checker refuses an output that overlaps an input column
        // or another output, so the kernel never reads what it writes.
        let mut lambda = (self.lambda.try_readwrite()).map_err(overlap("lambda_rad2_per_s2"))?;
        let mut positions = (self.positions.try_readwrite()).map_err(overlap("positions_m"))?;
        let mut n_roots = (self.n_roots.try_readwrite()).map_err(overlap("n_roots"))?;
        let [c, s, f] = FLAGS;
        let [complex, sing, non_finite] = &self.flags;
        let mut complex_roots = complex.try_readwrite().map_err(overlap(c))?;
        let mut singular = sing.try_readwrite().map_err(overlap(s))?;
        let mut non_finite_input = non_finite.try_readwrite().map_err(overlap(f))?;
        let rows = batch::Rows {
            lambda: lambda.as_slice_mut()?,
            positions: positions.as_slice_mut()?,
            n_roots: n_roots.as_slice_mut()?,
            complex_roots: flag_bytes(complex_roots.as_slice_mut()?),
            singular: flag_bytes(singular.as_slice_mut()?),
            non_finite_input: flag_bytes(non_finite_input.as_slice_mut()?),
        };
        py.detach(|| batch::run(batch, columns, n, rows))
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }
}

/// A bool array's bytes, for batch::Rows.
fn flag_bytes(flags: &mut [bool]) -> &mut [u8] {
    // SAFETY: bool and u8 have the same size and alignment, and batch::run writes only 0 or 1,
    // so the bools stay valid.
    unsafe { std::slice::from_raw_parts_mut(flags.as_mut_ptr().cast::<u8>(), flags.len()) }
}

#[pymethods]
impl Kernel {
    #[getter]
    fn name(&self) -> &'static str {
        self.info.name
    }

    /// Input column names, in the kernel's order.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.info.inputs.to_vec()
    }

    /// The solved locations (metres, Γ_TRA), in the order of `positions_m`.
    #[getter]
    fn outputs(&self) -> Vec<&'static str> {
        self.info.solved.to_vec()
    }

    fn __repr__(&self) -> String {
        format!("rollaxis.kernel({:?})", self.info.name)
    }

    /// The kernel's inputs for one design (default: the embedded one), by name: what
    /// `rollaxis solve --kernel NAME` hands the kernel. Raises `ValueError` when the design does
    /// not meet the kernel's assumptions (e.g. mounts out of the mounting plane).
    #[pyo3(signature = (design = None))]
    fn inputs_for(&self, design: Option<&Design>) -> PyResult<Vec<(&'static str, f64)>> {
        let loaded = Design::loaded(design)?;
        let gamma = loaded.gamma_design().map_err(report_error)?;
        let values = rollaxis::design::kernel::inputs_for(&gamma, self.info)
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", loaded.origin)))?;
        Ok(self.info.inputs.iter().copied().zip(values).collect())
    }

    #[pyo3(signature = (columns = None, *, out = None, **kwargs))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        columns: Option<&Bound<'py, PyDict>>,
        out: Option<&Bound<'py, PyDict>>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let given = PyDict::new(py);
        for d in [columns, kwargs].into_iter().flatten() {
            given.update(d.as_mapping())?;
        }
        for key in given.keys() {
            let key: String = key.extract()?;
            if !self.info.inputs.contains(&key.as_str()) {
                return Err(PyValueError::new_err(format!(
                    "`{key}` is not an input of kernel `{}` (inputs: {})",
                    self.info.name,
                    self.info.inputs.join(", ")
                )));
            }
        }
        let arrays = self
            .info
            .inputs
            .iter()
            .map(|name| {
                let column = given.get_item(name)?.ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "input `{name}` of kernel `{}` is missing",
                        self.info.name
                    ))
                })?;
                column.extract::<PyReadonlyArray1<'py, f64>>().map_err(|_| {
                    PyValueError::new_err(format!(
                        "input `{name}`: expected a 1-D float64 numpy array"
                    ))
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let slices = arrays
            .iter()
            .zip(self.info.inputs)
            .map(|(a, name)| {
                a.as_slice().map_err(|_| {
                    PyValueError::new_err(format!("input `{name}`: the array must be contiguous"))
                })
            })
            .collect::<PyResult<Vec<&[f64]>>>()?;
        let n = slices.first().map_or(0, |s| s.len());
        if let Some((name, s)) = self
            .info
            .inputs
            .iter()
            .zip(&slices)
            .find(|(_, s)| s.len() != n)
        {
            return Err(PyValueError::new_err(format!(
                "input `{name}` has {} values, `{}` has {n}: every column needs one per design",
                s.len(),
                self.info.inputs[0]
            )));
        }
        let info = self.info;
        let batch = info.eval_batch;
        let solved = info.solved.len();
        let outputs = match out {
            Some(given) => {
                let outputs = Outputs::given(given, n, solved)?;
                outputs.run_into(py, batch, &slices, n)?;
                outputs
            }
            None => Outputs::new(py, batch, &slices, n, solved)?,
        };
        let d = match out {
            Some(given) => given.clone(),
            None => PyDict::new(py),
        };
        d.set_item("lambda_rad2_per_s2", outputs.lambda)?;
        d.set_item("positions_m", outputs.positions)?;
        d.set_item("n_roots", outputs.n_roots)?;
        let [complex_roots, singular, non_finite_input] = outputs.flags;
        for (key, flag) in FLAGS
            .into_iter()
            .zip([complex_roots, singular, non_finite_input])
        {
            d.set_item(key, flag)?;
        }
        Ok(d)
    }
}
