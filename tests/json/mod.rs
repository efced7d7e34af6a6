//! Reading the oracle's JSON files (`tests/oracle/`), for the tests that compare with them.

use nalgebra::DMatrix;
use serde_json::Value;

/// The file at `path` below `tests/oracle/`.
pub fn read(path: &str) -> Value {
    let path = format!("{}/tests/oracle/{path}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A JSON list of numbers.
pub fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A JSON list of rows.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// Largest error relative to max(1, |expected|) (`relative`), or absolute.
pub fn max_error(got: &[f64], expected: &[f64], relative: bool) -> f64 {
    assert_eq!(got.len(), expected.len());
    got.iter()
        .zip(expected)
        .map(|(g, e)| (g - e).abs() / if relative { e.abs().max(1.0) } else { 1.0 })
        .fold(0.0, f64::max)
}

/// The entries of `m` row by row, as the JSON files list them.
pub fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}
