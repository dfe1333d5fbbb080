//! `mps.Operators`: the core's MPS operators on the caller's own points (`mps_core::operators::PointSet`).

use crate::case::to_toml;
use mps_core::operators::{PointSet, PointSetError};
use mps_core::weight::WeightSpec;
use mps_core::Vector;
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

enum Points {
    Two(PointSet<2>),
    Three(PointSet<3>),
}

/// The MPS operators on a point set: `Operators(points, spacing, radius=2.1, weight="standard")`.
#[pyclass(name = "Operators", module = "mps._mps", frozen)]
pub(crate) struct PyOperators {
    points: Points,
}

fn value_error(e: PointSetError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// `(N, D)` rows of a float64 array as vectors; `ValueError` naming the expected shape.
pub(crate) fn vectors_of<const D: usize>(
    array: &PyReadonlyArray2<'_, f64>,
    rows: Option<usize>,
    what: &str,
) -> PyResult<Vec<Vector<D>>> {
    let shape = array.shape();
    if shape[1] != D || rows.is_some_and(|n| shape[0] != n) {
        let n = rows.map_or("N".to_owned(), |n| n.to_string());
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape ({n}, {D}), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    let view = array.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|r| Vector::<D>::from_fn(|d, _| r[d]))
        .collect())
}

/// `(N, D)` float64 array of vectors.
pub(crate) fn array_of<'py, const D: usize>(
    py: Python<'py>,
    v: &[Vector<D>],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = v.iter().flat_map(|x| x.iter().copied()).collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), D])
}

macro_rules! with_points {
    ($points:expr, $set:ident => $body:expr) => {
        match $points {
            Points::Two($set) => $body,
            Points::Three($set) => $body,
        }
    };
}

#[pymethods]
impl PyOperators {
    /// `points` float64 (N, 2) or (N, 3) [m] on a lattice of `spacing` l0 [m]; `radius` the
    /// effective radius in l0; `weight` `"standard"` (the book's `r_e/r − 1`) or a dict such as
    /// `{"kind": "bounded", "min_distance": 0.5}`, as the case file's `scheme.weight`.
    #[new]
    #[pyo3(signature = (points, spacing, radius = 2.1, weight = None))]
    fn new(
        points: PyReadonlyArray2<'_, f64>,
        spacing: f64,
        radius: f64,
        weight: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let weight: WeightSpec = match weight {
            None => WeightSpec::Standard,
            Some(w) => {
                let value = match w.extract::<String>() {
                    Ok(kind) => toml::Value::Table(toml::Table::from_iter([(
                        "kind".to_owned(),
                        toml::Value::String(kind),
                    )])),
                    Err(_) => to_toml(w)?,
                };
                value
                    .try_into()
                    .map_err(|e| PyValueError::new_err(format!("weight: {e}")))?
            }
        };
        let points = match points.shape()[1] {
            2 => Points::Two(
                PointSet::new(
                    vectors_of::<2>(&points, None, "points")?,
                    spacing,
                    radius,
                    weight,
                )
                .map_err(value_error)?,
            ),
            3 => Points::Three(
                PointSet::new(
                    vectors_of::<3>(&points, None, "points")?,
                    spacing,
                    radius,
                    weight,
                )
                .map_err(value_error)?,
            ),
            d => {
                return Err(PyValueError::new_err(format!(
                    "points: expected shape (N, 2) or (N, 3), got (N, {d})"
                )))
            }
        };
        Ok(PyOperators { points })
    }

    fn __len__(&self) -> usize {
        with_points!(&self.points, s => s.len())
    }

    /// The lattice reference number density n⁰ for the radius.
    #[getter]
    fn n0(&self) -> f64 {
        with_points!(&self.points, s => s.reference().n0_density)
    }

    /// The lattice Laplacian coefficient λ [m²] for the radius.
    #[getter]
    fn lam(&self) -> f64 {
        with_points!(&self.points, s => s.reference().lambda)
    }

    /// The neighbours of point `i` within the radius, ascending, uint32.
    fn neighbours<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray1<u32>>> {
        with_points!(&self.points, s => {
            if i >= s.len() {
                return Err(PyValueError::new_err(format!("point {i} of {}", s.len())));
            }
            Ok(PyArray1::from_slice(py, s.neighbours().of(i)))
        })
    }

    /// Number density at every point, float64 (N,).
    fn number_density<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_points!(&self.points, s => PyArray1::from_vec(py, s.number_density()))
    }

    /// Gradient of a scalar field float64 (N,), float64 (N, D).
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        field: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let field = field.as_array().to_vec();
        with_points!(&self.points, s => array_of(py, &s.gradient(&field).map_err(value_error)?))
    }

    /// Divergence of a vector field float64 (N, D), float64 (N,).
    fn divergence<'py>(
        &self,
        py: Python<'py>,
        field: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let out = match &self.points {
            Points::Two(s) => s.divergence(&vectors_of::<2>(&field, Some(s.len()), "field")?),
            Points::Three(s) => s.divergence(&vectors_of::<3>(&field, Some(s.len()), "field")?),
        };
        Ok(PyArray1::from_vec(py, out.map_err(value_error)?))
    }

    /// Laplacian of a scalar field float64 (N,), float64 (N,).
    fn laplacian<'py>(
        &self,
        py: Python<'py>,
        field: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let field = field.as_array().to_vec();
        with_points!(&self.points, s => Ok(PyArray1::from_vec(py, s.laplacian(&field).map_err(value_error)?)))
    }
}
