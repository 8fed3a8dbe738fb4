//! The inverse of the joint-space inertia matrix, from CRBA and an in-place Cholesky
//! factorisation `M = L·Lᵀ`.

use nalgebra::DMatrix;

use super::check_inputs;
use crate::{Data, Error, Model};

/// `M(q)⁻¹` into `data.mass_matrix_inverse` (also leaves `M(q)` in `data.mass_matrix`).
/// Allocation-free. Fails if `M` is not positive definite (a massless subtree).
pub fn mass_matrix_inverse<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    super::crba::run(model, data, q);
    let n = model.nv();
    let l = &mut data.scratch.cholesky;
    l.copy_from(&data.mass_matrix);
    for j in 0..n {
        let mut d = l[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::InvalidModel {
                reason: format!(
                    "the joint-space inertia matrix is singular at joint {j} (a massless subtree)"
                ),
            });
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = l[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    // Solve L·Lᵀ·X = I column by column.
    let x = &mut data.mass_matrix_inverse;
    for c in 0..n {
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l[(i, k)] * x[(k, c)];
            }
            x[(i, c)] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = x[(i, c)];
            for k in i + 1..n {
                s -= l[(k, i)] * x[(k, c)];
            }
            x[(i, c)] = s / l[(i, i)];
        }
    }
    Ok(&data.mass_matrix_inverse)
}
