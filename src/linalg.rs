//! Small dense linear algebra on `f64`: 3-vectors and a Gaussian-elimination
//! solver for the few-unknown systems of homography fitting and ray geometry.
//!
//! No thesis equations live here; this is plumbing for [`crate::gridmap`] and
//! [`crate::triangulate`]. Callers own conditioning (normalise coordinates
//! before fitting).

/// A 3-vector.
pub type Vec3 = [f64; 3];

/// Pivot magnitude below which a system is treated as singular.
pub const SINGULAR_PIVOT: f64 = 1e-300;

/// `a + b`.
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a - b`.
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `s * a`.
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Dot product.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product.
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm.
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` for a zero or non-finite vector.
pub fn normalize(a: Vec3) -> Option<Vec3> {
    let n = norm(a);
    if n > 0.0 && n.is_finite() {
        Some(scale(a, 1.0 / n))
    } else {
        None
    }
}

/// Solve the dense `n x n` system `a x = b` in place by Gaussian elimination
/// with partial pivoting. `a` is row-major (`a[i * n + j]`); on success `b`
/// holds `x`. Returns `None` when a pivot is below [`SINGULAR_PIVOT`] relative
/// to the largest entry of `a`.
pub fn solve_in_place(a: &mut [f64], b: &mut [f64], n: usize) -> Option<()> {
    if a.len() != n * n || b.len() != n {
        return None;
    }
    let amax = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(amax > 0.0 && amax.is_finite()) {
        return None;
    }
    for col in 0..n {
        let mut piv = col;
        for row in col + 1..n {
            if a[row * n + col].abs() > a[piv * n + col].abs() {
                piv = row;
            }
        }
        if a[piv * n + col].abs() <= SINGULAR_PIVOT.max(amax * 1e-14) {
            return None;
        }
        if piv != col {
            for j in 0..n {
                a.swap(col * n + j, piv * n + j);
            }
            b.swap(col, piv);
        }
        let p = a[col * n + col];
        for row in col + 1..n {
            let f = a[row * n + col] / p;
            if f != 0.0 {
                for j in col..n {
                    a[row * n + j] -= f * a[col * n + j];
                }
                b[row] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for j in col + 1..n {
            s -= a[col * n + j] * b[j];
        }
        b[col] = s / a[col * n + col];
    }
    b.iter().all(|v| v.is_finite()).then_some(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn solves_a_3x3_system() {
        let mut a = vec![2.0, 1.0, -1.0, -3.0, -1.0, 2.0, -2.0, 1.0, 2.0];
        let mut b = vec![8.0, -11.0, -3.0];
        solve_in_place(&mut a, &mut b, 3).unwrap();
        assert_relative_eq!(b[0], 2.0, epsilon = 1e-12);
        assert_relative_eq!(b[1], 3.0, epsilon = 1e-12);
        assert_relative_eq!(b[2], -1.0, epsilon = 1e-12);
    }

    #[test]
    fn rejects_a_singular_system() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 2.0];
        assert!(solve_in_place(&mut a, &mut b, 2).is_none());
    }

    #[test]
    fn cross_is_orthogonal() {
        let c = cross([1.0, 2.0, 3.0], [-2.0, 0.5, 4.0]);
        assert_relative_eq!(dot(c, [1.0, 2.0, 3.0]), 0.0, epsilon = 1e-12);
        assert_relative_eq!(dot(c, [-2.0, 0.5, 4.0]), 0.0, epsilon = 1e-12);
    }
}
