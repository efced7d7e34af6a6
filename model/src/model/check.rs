//! Validation of the numbers in a description.

use super::{Problem, Warning};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};

/// Relative tolerance of the inertia checks: a tensor is accepted as symmetric
/// when `|I − Iᵀ| ≤ tol · max|I|`, as positive semi-definite when its smallest
/// eigenvalue is `≥ −tol · trace(I)`, and it meets the triangle inequality when
/// `Iᵢ + Iⱼ ≥ Iₖ − tol · trace(I)` for its principal moments.
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// An error naming `what` unless all `values` are finite.
pub(super) fn finite(what: impl FnOnce() -> String, values: &[f64]) -> Result<(), Problem> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Problem::NonFinite { what: what() })
    }
}

pub(super) fn axis(joint: &str, axis: &Vector3<f64>) -> Result<(), Problem> {
    if axis.iter().all(|x| x.is_finite()) && axis.norm() > 1e-12 {
        Ok(())
    } else {
        Err(Problem::BadAxis { joint: joint.into(), axis: [axis.x, axis.y, axis.z] })
    }
}

pub(super) fn transform(what: &str, x: &Transform<f64>) -> Result<(), Problem> {
    finite(|| what.into(), x.rot.as_slice())?;
    finite(|| what.into(), x.trans.as_slice())
}

/// Checks a link's mass and inertia; returns a warning for the triangle inequality.
pub(super) fn inertia(link: &str, mass: f64, com: &Vector3<f64>, i: &Matrix3<f64>) -> Result<Option<Warning>, Problem> {
    finite(|| format!("the mass of link `{link}`"), &[mass])?;
    finite(|| format!("the centre of mass of link `{link}`"), com.as_slice())?;
    finite(|| format!("the inertia of link `{link}`"), i.as_slice())?;
    if mass < 0.0 {
        return Err(Problem::NegativeMass { link: link.into(), mass });
    }
    let invalid = |reason: String| Problem::InvalidInertia { link: link.into(), reason };
    let scale = i.amax();
    if (i - i.transpose()).amax() > INERTIA_TOLERANCE * scale {
        return Err(invalid("it is not symmetric".into()));
    }
    let moments = principal_moments(i);
    let tol = INERTIA_TOLERANCE * i.trace();
    if moments[0] < -tol {
        return Err(invalid(format!(
            "it is not positive semi-definite (principal moments {}, {}, {})",
            moments[0], moments[1], moments[2]
        )));
    }
    if moments[0] + moments[1] < moments[2] - tol {
        return Ok(Some(Warning::TriangleInequality { link: link.into(), moments }));
    }
    Ok(None)
}

/// The eigenvalues of the symmetric `i`, ascending; exactly its diagonal when
/// it is diagonal (so that messages show the numbers of the file).
fn principal_moments(i: &Matrix3<f64>) -> [f64; 3] {
    let diagonal = i[(0, 1)] == 0.0 && i[(0, 2)] == 0.0 && i[(1, 2)] == 0.0;
    let mut moments = if diagonal { i.diagonal() } else { i.symmetric_eigenvalues() };
    moments.as_mut_slice().sort_by(f64::total_cmp);
    [moments[0], moments[1], moments[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(a, b, c))
    }

    #[test]
    fn inertia_checks() {
        let com = Vector3::zeros();
        assert_eq!(inertia("l", 1.0, &com, &diag(1.0, 1.0, 1.0)), Ok(None));
        let w = inertia("puma1", 0.0, &com, &diag(0.0, 0.35, 0.0)).unwrap().unwrap();
        assert!(w.to_string().contains("triangle inequality"), "{w}");
        let e = inertia("l", 1.0, &com, &diag(1.0, -1.0, 1.0)).unwrap_err();
        assert!(
            e.to_string().starts_with("link `l` has an invalid inertia tensor: it is not positive semi-definite"),
            "{e}"
        );
        let mut asym = diag(1.0, 1.0, 1.0);
        asym[(0, 1)] = 0.1;
        assert_eq!(
            inertia("l", 1.0, &com, &asym).unwrap_err().to_string(),
            "link `l` has an invalid inertia tensor: it is not symmetric"
        );
        assert_eq!(
            inertia("l", -2.0, &com, &diag(1.0, 1.0, 1.0)).unwrap_err().to_string(),
            "link `l` has negative mass -2"
        );
        assert_eq!(
            inertia("l", f64::NAN, &com, &diag(1.0, 1.0, 1.0)).unwrap_err().to_string(),
            "the mass of link `l` is not a finite number"
        );
    }

    #[test]
    fn axis_checks() {
        assert!(axis("j", &Vector3::new(0.0, 0.0, 2.0)).is_ok());
        assert_eq!(
            axis("j", &Vector3::zeros()).unwrap_err().to_string(),
            "joint `j` has axis [0, 0, 0]: it must be a non-zero finite vector"
        );
        assert!(axis("j", &Vector3::new(f64::INFINITY, 0.0, 0.0)).is_err());
    }
}
