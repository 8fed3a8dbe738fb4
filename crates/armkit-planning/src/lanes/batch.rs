//! One lane width's batch checker: the joint values, frames and sphere tests of `N`
//! configurations, and the CPU-specific compilations of the check.

use armkit_collision::{RobotGeometry, Scene};

use super::{LaneChain, LaneF32, LaneFrames, LaneSpheres, MAX_ANGLE};
use crate::error::Result;
use crate::table_cache::TableCache;

/// The lane state of one width: joint values `q[j][l]` (joint `j`, lane `l`), the posed
/// frames and the sphere robot with its scene.
#[derive(Clone, Debug)]
pub struct LaneBatch<const N: usize> {
    /// The compilation of the check this CPU runs, chosen once.
    kernel: Kernel,
    q: Vec<[f64; N]>,
    frames: LaneFrames<N>,
    spheres: LaneSpheres<N>,
}

/// The compilations of the batch check (off x86-64, only the portable one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
enum Kernel {
    /// AVX-512 (sixteen lanes on a CPU that has it).
    Avx512,
    /// AVX2 and FMA.
    Avx2,
    /// The build target's baseline.
    Portable,
}

impl Kernel {
    /// The fastest compilation for `N` lanes on this CPU.
    fn detect<const N: usize>() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if N > 8 && has_avx512() {
                return Self::Avx512;
            }
            if has!("avx2") && has!("fma") {
                return Self::Avx2;
            }
        }
        Self::Portable
    }
}

/// The configurations of one lane check.
#[derive(Clone, Copy, Debug)]
enum Input<'a, const N: usize> {
    /// Already in [`LaneBatch::q`] (and in range).
    Gathered,
    /// The states `a + t[l]·d` of a straight segment, built in the lanes.
    Along {
        a: &'a [f64],
        d: &'a [f64],
        t: [f64; N],
    },
}

impl<const N: usize> LaneBatch<N> {
    /// The batch checker of `geometry` (links moving with `link_joint`) in `scene`; builds the
    /// robot's self-collision tables, or reads them from `cache`.
    pub fn new(
        chain: &LaneChain,
        geometry: &RobotGeometry,
        link_joint: &[Option<usize>],
        scene: &Scene,
        cache: Option<&dyn TableCache>,
    ) -> Result<Self> {
        Ok(Self {
            kernel: Kernel::detect::<N>(),
            q: vec![[0.0; N]; chain.dof()],
            frames: chain.frames(),
            spheres: LaneSpheres::new(chain, geometry, link_joint, scene, cache)?,
        })
    }

    /// The same robot in another scene, sharing the self-collision tables.
    pub fn with_scene(&self, chain: &LaneChain, scene: &Scene) -> Result<Self> {
        Ok(Self {
            spheres: self.spheres.with_scene(chain, scene)?,
            ..self.clone()
        })
    }

    /// Whether every configuration of `qs` (`dim` each) is free; `None` when a joint value is
    /// outside the range the lanes take.
    pub fn all_valid(&mut self, chain: &LaneChain, qs: &[f64], dim: usize) -> Option<bool> {
        for batch in qs.chunks(dim * N) {
            if !self.gather(batch, dim) {
                return None;
            }
            if self.collide(chain, Input::Gathered, None) == Some(true) {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Whether the states `a + t·d` for every `t` of `ts` are free; `None` when a joint value
    /// is outside the range the lanes take.
    pub fn all_valid_along(
        &mut self,
        chain: &LaneChain,
        a: &[f64],
        d: &[f64],
        ts: &[f64],
    ) -> Option<bool> {
        for batch in ts.chunks(N) {
            let t = std::array::from_fn(|l| batch[l.min(batch.len() - 1)]);
            if self.collide(chain, Input::Along { a, d, t }, None)? {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Whether the pieces of half-widths `half` about the configurations `qs` of the segment
    /// of displacement `dq` are free; `None` when the spheres' motion is unbounded, `Some(false)`
    /// also for a joint value outside the lanes' range or a bad half-width.
    pub fn all_valid_swept(
        &mut self,
        chain: &LaneChain,
        qs: &[f64],
        dim: usize,
        dq: &[f64],
        half: &[f64],
    ) -> Option<bool> {
        if !self.spheres.set_sweep(dq) {
            return None;
        }
        for (batch, halves) in qs.chunks(dim * N).zip(half.chunks(N)) {
            if !self.gather(batch, dim) || !halves.iter().all(|h| h.is_finite() && *h >= 0.0) {
                return Some(false);
            }
            let h = LaneF32(std::array::from_fn(|l| {
                halves[l.min(halves.len() - 1)] as f32
            }));
            if self.collide(chain, Input::Gathered, Some(h)) == Some(true) {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Gathers configurations `batch` (at most `N`, `dim` each) into `q`, repeating the last
    /// one; `false` when a joint value is outside the range the lanes take.
    fn gather(&mut self, batch: &[f64], dim: usize) -> bool {
        let count = batch.len() / dim;
        for (j, lanes) in self.q.iter_mut().enumerate() {
            for (l, v) in lanes.iter_mut().enumerate() {
                *v = batch[l.min(count - 1) * dim + j];
            }
        }
        self.q.iter().flatten().all(|v| v.abs() <= MAX_ANGLE)
    }

    /// Whether any of the configurations of `input` collides; with `half`, grown over pieces
    /// of those half-widths of the segment set up by [`LaneSpheres::set_sweep`]. `None` when a
    /// joint value of `input` is outside the range the lanes take (never for
    /// [`Input::Gathered`], which `gather` range-checked).
    fn collide(
        &mut self,
        chain: &LaneChain,
        input: Input<N>,
        half: Option<LaneF32<N>>,
    ) -> Option<bool> {
        match self.kernel {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Kernel::detect` found every feature the function enables (`has_avx512`
            // checks AVX2 and FMA too: a virtual machine may mask any of them).
            Kernel::Avx512 => unsafe { collide_avx512(self, chain, input, half) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Kernel::detect` found AVX2 and FMA, the only features the function
            // enables.
            Kernel::Avx2 => unsafe { collide_avx2(self, chain, input, half) },
            _ => collide_portable::<N, NATIVE_FMA>(self, chain, input, half),
        }
    }
}

/// Whether the CPU has every feature the sixteen-lane check is compiled for: the AVX-512
/// subsets, and AVX2 and FMA, which a CPU with AVX-512F has but a virtual machine may mask.
pub fn has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        has!("avx2")
            && has!("fma")
            && has!("avx512f")
            && has!("avx512vl")
            && has!("avx512dq")
            && has!("avx512bw")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the build target always has fused multiply-add (every aarch64 CPU does).
const NATIVE_FMA: bool = cfg!(any(target_arch = "aarch64", target_feature = "fma"));

/// [`collide_portable`] compiled for AVX-512: one instruction per sixteen lanes, comparisons
/// into mask registers, multiply-adds fused.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,avx512bw")]
unsafe fn collide_avx512<const N: usize>(
    b: &mut LaneBatch<N>,
    chain: &LaneChain,
    input: Input<N>,
    half: Option<LaneF32<N>>,
) -> Option<bool> {
    collide_portable::<N, true>(b, chain, input, half)
}

/// [`collide_portable`] compiled for AVX2 and FMA: one instruction per eight lanes,
/// multiply-adds fused.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn collide_avx2<const N: usize>(
    b: &mut LaneBatch<N>,
    chain: &LaneChain,
    input: Input<N>,
    half: Option<LaneF32<N>>,
) -> Option<bool> {
    collide_portable::<N, true>(b, chain, input, half)
}

/// Forward kinematics and sphere tests of a batch; `FUSED` only where the CPU has FMA
/// (elsewhere a fused multiply-add is a slow library call). `None` when a joint value is
/// outside the range the lanes take.
#[inline(always)]
fn collide_portable<const N: usize, const FUSED: bool>(
    b: &mut LaneBatch<N>,
    chain: &LaneChain,
    input: Input<N>,
    half: Option<LaneF32<N>>,
) -> Option<bool> {
    if let Input::Along { a, d, t } = input {
        let mut in_range = true;
        for (lanes, (&aj, &dj)) in b.q.iter_mut().zip(a.iter().zip(d)) {
            for (v, &tl) in lanes.iter_mut().zip(&t) {
                *v = aj + tl * dj;
                in_range &= v.abs() <= MAX_ANGLE;
            }
        }
        if !in_range {
            return None;
        }
    }
    chain.forward::<N, FUSED>(&b.q, &mut b.frames);
    Some(match half {
        None => b.spheres.any_collision::<FUSED>(&b.q, &b.frames),
        Some(h) => b.spheres.any_collision_swept::<FUSED>(&b.frames, h),
    })
}
