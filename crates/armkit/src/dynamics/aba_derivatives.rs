//! Analytic derivatives of forward dynamics (Carpentier & Mansard, RSS 2018; pinocchio's
//! `computeABADerivatives`): `q̈ = ABA(q, v, τ)` satisfies `RNEA(q, v, q̈) = τ`, so
//! `∂q̈/∂q = −M⁻¹·∂τ/∂q`, `∂q̈/∂v = −M⁻¹·∂τ/∂v` and `∂q̈/∂τ = M⁻¹`, with the RNEA derivatives
//! taken at `a = q̈` and `M⁻¹` from the articulated-body recursion ([`super::minv`]).

use nalgebra::DMatrix;

use super::world::world_axes_and_inertias;
use super::{check_forces, check_inputs};
use crate::spatial::Force;
use crate::{Data, Error, Model};

/// The three partial derivatives of forward dynamics, borrowed from `data`.
#[derive(Clone, Copy, Debug)]
pub struct AbaDerivatives<'a> {
    /// `∂q̈/∂q`, nv × nv [1/s²] (`data.derivatives.ddq_dq`).
    pub ddq_dq: &'a DMatrix<f64>,
    /// `∂q̈/∂v`, nv × nv [1/s] (`data.derivatives.ddq_dv`).
    pub ddq_dv: &'a DMatrix<f64>,
    /// `∂q̈/∂τ = M(q)⁻¹`, full symmetric (`data.mass_matrix_inverse`).
    pub ddq_dtau: &'a DMatrix<f64>,
}

/// The derivatives of [`super::aba`] at `(q, v, τ)` into `data.derivatives.ddq_dq`, `.ddq_dv`
/// and `data.mass_matrix_inverse`; also leaves `q̈` in `data.ddq`, `M` in `data.mass_matrix`
/// and the RNEA derivatives at `q̈` in `data.derivatives`. Allocation-free.
pub fn aba_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<AbaDerivatives<'a>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("tau", tau)])?;
    run(model, data, q, v, tau, None)?;
    Ok(borrow(data))
}

/// [`aba_derivatives`] of [`super::aba_with_forces`], with external forces `fext[i]` on each
/// joint's body (joint frame, applied by the environment on the robot).
pub fn aba_derivatives_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: &[Force],
) -> Result<AbaDerivatives<'a>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("tau", tau)])?;
    check_forces(model, fext)?;
    run(model, data, q, v, tau, Some(fext))?;
    Ok(borrow(data))
}

fn borrow(data: &Data) -> AbaDerivatives<'_> {
    AbaDerivatives {
        ddq_dq: &data.derivatives.ddq_dq,
        ddq_dv: &data.derivatives.ddq_dv,
        ddq_dtau: &data.mass_matrix_inverse,
    }
}

fn run(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    fext: Option<&[Force]>,
) -> Result<(), Error> {
    super::aba::run(model, data, q, v, tau, fext);
    world_axes_and_inertias(model, data, q);
    super::minv::from_world(model, data)?;
    // The RNEA derivatives read q̈ while writing into `data`: a copy of it.
    let mut ddq = std::mem::take(&mut data.derivatives.joint_vector);
    ddq.copy_from_slice(data.ddq.as_slice());
    super::rnea_derivatives::from_world(model, data, v, &ddq, fext);
    data.derivatives.joint_vector = ddq;
    let d = &mut data.derivatives;
    let minv = &data.mass_matrix_inverse;
    negative_product(minv, &d.dtau_dq, &mut d.ddq_dq);
    negative_product(minv, &d.dtau_dv, &mut d.ddq_dv);
    Ok(())
}

/// `out = −a·b` for square matrices of one size (a plain loop: nalgebra's product of dynamic
/// matrices may allocate packing buffers).
fn negative_product(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    if n == 0 {
        return;
    }
    let (a, b) = (a.as_slice(), b.as_slice());
    for (column, b_column) in out
        .as_mut_slice()
        .chunks_exact_mut(n)
        .zip(b.chunks_exact(n))
    {
        column.fill(0.0);
        for (a_column, &x) in a.chunks_exact(n).zip(b_column) {
            for (o, &y) in column.iter_mut().zip(a_column) {
                *o -= y * x;
            }
        }
    }
}
