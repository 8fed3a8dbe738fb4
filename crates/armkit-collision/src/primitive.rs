//! Scene primitives (spheres, boxes, cylinders, capsules) and the one sphere–primitive test,
//! generic over the arithmetic: `f64` for a single configuration ([`crate::SphereScene`]) and
//! the planner's vectors of `f32` lanes, one configuration per lane (armkit-planning's
//! `lanes`), so that both checkers run the same kernel.
//!
//! The test reduces every primitive to a core (a point, a box, a segment or a solid cylinder)
//! and an inflation: a sphere of radius `r` touches the primitive when its centre lies within
//! `r` plus the inflation of the core. Units: metres; world frame.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::Isometry3;

use crate::shape::ShapeKind;

/// The arithmetic of the sphere–primitive test: one number (`f64`) or a vector of lanes.
pub trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The scalar the primitives' parameters are stored in.
    type Scalar: Copy;
    /// Every lane set to `x`.
    fn splat(x: Self::Scalar) -> Self;
    /// Every lane zero.
    fn zero() -> Self;
    /// `self · b + c`, with one rounding when `FUSED` (on hardware with fused multiply-add).
    fn mul_add<const FUSED: bool>(self, b: Self, c: Self) -> Self;
    /// Lane-wise `|self|`.
    fn abs(self) -> Self;
    /// Lane-wise maximum.
    fn max(self, o: Self) -> Self;
    /// Lane-wise square root.
    fn sqrt(self) -> Self;
}

impl Lanes for f64 {
    type Scalar = f64;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn zero() -> Self {
        0.0
    }
    #[inline(always)]
    fn mul_add<const FUSED: bool>(self, b: Self, c: Self) -> Self {
        if FUSED {
            f64::mul_add(self, b, c)
        } else {
            self * b + c
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

/// A scene primitive about its centre, with its parameters in `S` (`f64`, or `f32` for the
/// lanes); the centre is kept by the caller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive<S> {
    /// A sphere of `radius` \[m\].
    Sphere {
        /// \[m\]
        radius: S,
    },
    /// A box: rows of the world-to-box rotation (row-major), half extents \[m\].
    Box {
        /// Row-major world-to-box rotation.
        rows: [S; 9],
        /// Half extents along the box axes \[m\].
        half: [S; 3],
    },
    /// A cylinder (a capsule when `capsule`): unit axis (world), half length of the axis
    /// segment \[m\], radius \[m\].
    Cylinder {
        /// Unit axis, world frame.
        axis: [S; 3],
        /// Half length of the axis segment \[m\].
        half_length: S,
        /// \[m\]
        radius: S,
        /// Whether the ends are hemispheres.
        capsule: bool,
    },
}

impl Primitive<f64> {
    /// The primitive of a shape whose frame is at `pose` in the world (`None` for meshes and
    /// convex hulls).
    pub fn from_shape(kind: &ShapeKind, pose: &Isometry3<f64>) -> Option<Self> {
        let rot = pose.rotation.to_rotation_matrix().into_inner();
        Some(match kind {
            ShapeKind::Sphere { radius } => Self::Sphere { radius: *radius },
            ShapeKind::Box { half_extents } => Self::Box {
                rows: std::array::from_fn(|k| rot[(k % 3, k / 3)]),
                half: [half_extents.x, half_extents.y, half_extents.z],
            },
            ShapeKind::Cylinder {
                radius,
                half_length,
            }
            | ShapeKind::Capsule {
                radius,
                half_length,
            } => Self::Cylinder {
                axis: [rot[(0, 2)], rot[(1, 2)], rot[(2, 2)]],
                half_length: *half_length,
                radius: *radius,
                capsule: matches!(kind, ShapeKind::Capsule { .. }),
            },
            _ => return None,
        })
    }

    /// The same primitive in single precision.
    pub fn to_f32(&self) -> Primitive<f32> {
        match *self {
            Self::Sphere { radius } => Primitive::Sphere {
                radius: radius as f32,
            },
            Self::Box { rows, half } => Primitive::Box {
                rows: rows.map(|x| x as f32),
                half: half.map(|x| x as f32),
            },
            Self::Cylinder {
                axis,
                half_length,
                radius,
                capsule,
            } => Primitive::Cylinder {
                axis: axis.map(|x| x as f32),
                half_length: half_length as f32,
                radius: radius as f32,
                capsule,
            },
        }
    }
}

impl<S: Copy> Primitive<S> {
    /// For a sphere of radius `r` whose centre is at offset `d` from the primitive's centre:
    /// the squared distance from the centre to the primitive's core and the reach, the largest
    /// distance at which the sphere still touches (`r` plus the core's inflation). The sphere
    /// touches when the squared distance is at most the reach squared; the lanes compare with
    /// `<` (their spheres are padded).
    #[inline(always)]
    pub fn sphere_reach<T: Lanes<Scalar = S>, const FUSED: bool>(
        &self,
        d: &[T; 3],
        r: T,
    ) -> (T, T) {
        match *self {
            Self::Sphere { radius } => (norm2::<T, FUSED>(d), r + T::splat(radius)),
            Self::Box { rows, half } => {
                let mut e2 = T::zero();
                for k in 0..3 {
                    let l = d[0].mul_add::<FUSED>(
                        T::splat(rows[3 * k]),
                        d[1].mul_add::<FUSED>(
                            T::splat(rows[3 * k + 1]),
                            d[2] * T::splat(rows[3 * k + 2]),
                        ),
                    );
                    let e = (l.abs() - T::splat(half[k])).max(T::zero());
                    e2 = e.mul_add::<FUSED>(e, e2);
                }
                (e2, r)
            }
            Self::Cylinder {
                axis,
                half_length,
                radius,
                capsule,
            } => {
                let axial = d[0].mul_add::<FUSED>(
                    T::splat(axis[0]),
                    d[1].mul_add::<FUSED>(T::splat(axis[1]), d[2] * T::splat(axis[2])),
                );
                let radial2 = (-axial)
                    .mul_add::<FUSED>(axial, norm2::<T, FUSED>(d))
                    .max(T::zero());
                let dz = (axial.abs() - T::splat(half_length)).max(T::zero());
                if capsule {
                    return (dz.mul_add::<FUSED>(dz, radial2), r + T::splat(radius));
                }
                let dr = (radial2.sqrt() - T::splat(radius)).max(T::zero());
                (dz.mul_add::<FUSED>(dz, dr * dr), r)
            }
        }
    }
}

/// `x² + y² + z²` of a vector of lanes.
#[inline(always)]
pub fn norm2<T: Lanes, const FUSED: bool>(v: &[T; 3]) -> T {
    v[2].mul_add::<FUSED>(v[2], v[1].mul_add::<FUSED>(v[1], v[0] * v[0]))
}
