//! The one conversion between rapier's vectors and nalgebra's (the implicit solve
//! works in nalgebra), and the cross-product matrix.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::Vector;

/// A rapier vector as nalgebra's.

#[inline]
pub(crate) fn v3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A nalgebra vector as rapier's.

#[inline]
pub(crate) fn to_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Cross-product matrix: [r]×·w = r × w.
#[inline]
pub(crate) fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// skew(r)·v is r × v.
    #[test]
    fn skew_is_the_cross_product() {
        let r = Vector3::new(0.3, -1.2, 2.0);
        let v = Vector3::new(-0.7, 0.4, 1.1);
        assert!((skew(&r) * v - r.cross(&v)).norm() < 1e-15);
    }
}
