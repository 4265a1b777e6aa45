//! NumPy arrays in and out: a batch of inputs, each one row `(K,)` or rows `(N, K)`, checked for shape and
//! finiteness, and outputs gathered row by row into `(N, ...)` arrays (no batch axis when every input was
//! one row). Matrices come out row-major, `(R, C)`, from the column-major arrays of the Rust side.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::error;

/// One input: `(K,)` or `(N, K)` float64 values, checked finite, copied into Rust.
#[derive(Debug)]
pub(crate) struct Input<const K: usize> {
    /// The argument's name, for messages.
    name: &'static str,
    /// The rows, one after another.
    data: Vec<f64>,
    /// N if the input was `(N, K)`; `None` for one row `(K,)`.
    rows: Option<usize>,
}

/// `value` as a C-contiguous float64 NumPy array of its own shape, or a one-line error naming `name`.
fn as_float_array<'py>(
    py: Python<'py>,
    name: &str,
    value: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let numpy = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", numpy.getattr("float64")?)?;
    let array = numpy
        .call_method("asarray", (value,), Some(&kwargs))
        .map_err(|e| {
            error(format!(
                "{name}: expected an array of numbers, got {}: {}",
                type_name(value),
                e.value(py)
            ))
        })?;
    let array = array
        .cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|e| error(format!("{name}: {e}")))?;
    // A view (a column of a larger array, a transposed one) is copied into C order first.
    let array = if array.is_c_contiguous() {
        array
    } else {
        numpy
            .call_method1("ascontiguousarray", (array,))?
            .cast_into::<numpy::PyArrayDyn<f64>>()
            .map_err(|e| error(format!("{name}: {e}")))?
    };
    array
        .try_readonly()
        .map_err(|e| error(format!("{name}: {e}")))
}

/// The Python type name of `value` (`list`, `numpy.ndarray`).
pub(crate) fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// A shape as Python writes it: `(6,)`, `(3, 6)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

impl<const K: usize> Input<K> {
    /// Reads `value`, which must be `(K,)` or `(N, K)` and finite.
    pub(crate) fn new(
        py: Python<'_>,
        name: &'static str,
        value: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let array = as_float_array(py, name, value)?;
        let shape = array.shape().to_vec();
        let rows = match shape.as_slice() {
            [k] if *k == K => None,
            [n, k] if *k == K => Some(*n),
            _ => {
                return Err(error(format!(
                    "{name}: expected shape ({K},) or (N, {K}), got {}",
                    shape_text(&shape)
                )));
            }
        };
        let data = array
            .as_slice()
            .map_err(|e| error(format!("{name}: {e}")))?
            .to_vec();
        if let Some(i) = data.iter().position(|v| !v.is_finite()) {
            let at = match rows {
                None => format!("{name}[{i}]"),
                Some(_) => format!("{name}[{}, {}]", i / K, i % K),
            };
            return Err(error(format!("{at} = {} is not a finite number", data[i])));
        }
        Ok(Input { name, data, rows })
    }

    /// The one row `(K,)` of zeros: the default of an optional input.
    pub(crate) fn zeros(name: &'static str) -> Self {
        Input {
            name,
            data: vec![0.0; K],
            rows: None,
        }
    }

    /// Row `i` of the batch (the one row of a `(K,)` input, whatever `i`).
    pub(crate) fn row(&self, i: usize) -> &[f64; K] {
        let start = if self.rows.is_some() { i * K } else { 0 };
        self.data[start..start + K]
            .try_into()
            .expect("a row is K values by construction")
    }

    /// Its values as the input was given: `(K,)` or `(N, K)`.
    pub(crate) fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let array = PyArray1::from_vec(py, self.data.clone());
        match self.rows {
            None => Ok(array.into_any()),
            Some(n) => Ok(array.reshape([n, K])?.into_any()),
        }
    }
}

/// What every input of a batch has in common: N, or `None` if each is one row.
pub(crate) trait Rows {
    /// N if `(N, K)`.
    fn rows(&self) -> Option<usize>;
    /// The argument's name.
    fn name(&self) -> &'static str;
}

impl<const K: usize> Rows for Input<K> {
    fn rows(&self) -> Option<usize> {
        self.rows
    }
    fn name(&self) -> &'static str {
        self.name
    }
}

/// The batch size of `inputs`: the N of those given as `(N, K)`, which must agree; `None` when every
/// input is one row.
pub(crate) fn batch(inputs: &[&dyn Rows]) -> PyResult<Option<usize>> {
    let mut found: Option<(usize, &'static str)> = None;
    for input in inputs {
        if let Some(n) = input.rows() {
            match found {
                Some((m, first)) if m != n => {
                    return Err(error(format!(
                        "{}: {n} rows, but {first} has {m}: the batched inputs must have the same N",
                        input.name()
                    )));
                }
                Some(_) => {}
                None => found = Some((n, input.name())),
            }
        }
    }
    Ok(found.map(|(n, _)| n))
}

/// One output of `L` values per row, a scalar (`L` = 1), a vector, or a column-major square matrix (4×4
/// for `L` = 16, 6×6 for `L` = 36), gathered row-major.
#[derive(Debug)]
pub(crate) struct Output<const L: usize> {
    data: Vec<f64>,
}

impl<const L: usize> Output<L> {
    /// An empty output for `rows` rows.
    pub(crate) fn new(rows: usize) -> Self {
        Output {
            data: Vec::with_capacity(rows * L),
        }
    }

    /// The side of the square matrix this output is, if it is one.
    fn side() -> Option<usize> {
        match L {
            16 => Some(4),
            36 => Some(6),
            _ => None,
        }
    }

    /// Appends one row's value, `values` column-major if a matrix.
    pub(crate) fn push(&mut self, values: &[f64; L]) {
        match Self::side() {
            Some(n) => {
                for r in 0..n {
                    for c in 0..n {
                        self.data.push(values[c * n + r]);
                    }
                }
            }
            None => self.data.extend_from_slice(values),
        }
    }

    /// The array: `(N,)`, `(N, L)` or `(N, n, n)` with a batch of N, else `()` as a float, `(L,)` or
    /// `(n, n)`.
    pub(crate) fn into_py(self, py: Python<'_>, rows: Option<usize>) -> PyResult<Bound<'_, PyAny>> {
        if rows.is_none() && L == 1 {
            return Ok(pyo3::types::PyFloat::new(py, self.data[0]).into_any());
        }
        let array = PyArray1::from_vec(py, self.data);
        let mut shape: Vec<usize> = rows.into_iter().collect();
        match (Self::side(), L) {
            (Some(n), _) => shape.extend([n, n]),
            (None, 1) => {}
            (None, l) => shape.push(l),
        }
        Ok(array.reshape(shape)?.into_any())
    }
}

/// A NumPy array of strings (dtype `<U…`) of `values`.
pub(crate) fn str_array<S: AsRef<str>>(
    py: Python<'_>,
    values: impl IntoIterator<Item = S>,
) -> PyResult<Bound<'_, PyAny>> {
    let values: Vec<String> = values.into_iter().map(|s| s.as_ref().to_owned()).collect();
    let list = PyList::new(py, values)?;
    let numpy = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "str")?;
    numpy.call_method("array", (list,), Some(&kwargs))
}

/// A `(N,)` float array of `values`.
pub(crate) fn f64_array(py: Python<'_>, values: impl IntoIterator<Item = f64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, values.into_iter().collect()).into_any()
}

/// A `(N, K)` float array of `rows`.
pub(crate) fn rows_array<const K: usize>(
    py: Python<'_>,
    rows: impl IntoIterator<Item = [f64; K]>,
) -> PyResult<Bound<'_, PyAny>> {
    let data: Vec<f64> = rows.into_iter().flatten().collect();
    let n = data.len() / K;
    Ok(PyArray1::from_vec(py, data).reshape([n, K])?.into_any())
}

/// A `(R, C)` float array of a nalgebra matrix (row-major, as NumPy's default).
pub(crate) fn matrix_array<'py, R, C, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyAny>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::Storage<f64, R, C>,
{
    let (r, c) = m.shape();
    let data: Vec<f64> = m
        .row_iter()
        .flat_map(|row| row.iter().copied().collect::<Vec<_>>())
        .collect();
    Ok(PyArray1::from_vec(py, data).reshape([r, c])?.into_any())
}
