//! Self-collision tables: for two bodies whose relative pose depends on at most three revolute
//! joints (a wrist against the forearm, the upper arm against the base), one bit per cell of
//! those joints' angles, set when no checked sphere pair of the two bodies can touch anywhere
//! in the cell. A lookup replaces the sphere tests of the lanes whose cells are set.
//!
//! A table may also leave out the joint at one body's end of the chain between them (the tool
//! flange against the upper arm: four joints, one too many): the second body's own joint, or
//! the first joint after the first body. That body's spheres then count as swept about the
//! joint's axis, tori, so that the relative pose of the tori depends on the other joints only.
//! The distance from a point to the torus about `z` whose tube circle has radius `ρ` at height
//! `h` is `√((√(x² + y²) − ρ)² + (z − h)²)`, exact, so the table is as tight as the sweep allows.
//!
//! The relative pose of a body and its descendant is a function of the joints between them
//! only, and 2π-periodic in each revolute joint, so a table covers one period in `2ᵏ` cells
//! per joint. A cell is set when, at its centre, every sphere pair is farther apart than its
//! padded radii plus the distance the spheres can move within the cell (their lever arms
//! about the table's joints times half a cell, [`super::LaneChain::lever_arms`]) plus
//! [`MARGIN`] for the single-precision rounding of the table's own forward kinematics. A set
//! cell is therefore free in exact arithmetic for every configuration in it; an unset cell
//! says nothing, and its lanes are tested sphere by sphere.

use super::chain::{LaneChain, LaneFrame};
use super::vector::{LaneF32, LaneMask};
use crate::table_cache::Digest;

/// Distance added to every cell's clearance bound \[m\]: far above the rounding of posing the
/// cell centres in single precision (micrometres).
pub const MARGIN: f32 = 1e-4;

/// Cells per joint, as a power of two, for tables over one, two and three joints (4 096
/// cells of 1.5 mrad; 256² of 25 mrad; 64³ of 98 mrad: 512 B to 32 KiB of bits).
fn cells_log2(joints: usize) -> u32 {
    match joints {
        1 => 12,
        2 => 8,
        _ => 6,
    }
}

/// Cells per period of the joint angles given to [`SelfTable::unknown`], as a power of two (the
/// finest table's); a table of `2^shift` cells per joint reads the top `shift` bits.
pub const FINE_SHIFT: u32 = 12;

/// Cells posed at once while building a table.
const LANES: usize = 16;

/// Largest number of joints a table spans.
pub const MAX_JOINTS: usize = 3;

/// Which body of a table's pair, if any, counts as swept about a joint's axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    /// Neither: the table spans every joint between the bodies.
    None,
    /// The second body, about its own joint.
    Second,
    /// The first body, about the given joint (the first after it on the way to the second).
    First(usize),
}

/// A sphere of one of the two bodies, in its body's turned frame: centre \[m\], padded radius
/// \[m\], and the sum of its lever arms about the table's joints \[m/rad\].
#[derive(Clone, Copy, Debug)]
pub struct TableSphere {
    pub centre: [f32; 3],
    pub radius: f32,
    pub arm: f32,
}

/// The free cells of one body pair.
#[derive(Clone, Debug)]
pub struct SelfTable {
    /// The joints the relative pose depends on (one to [`MAX_JOINTS`]).
    joints: Vec<usize>,
    /// Cells per joint: `1 << shift`.
    shift: u32,
    /// Bit `Σₘ cₘ << (shift·m)` set when cell `(c₀, c₁, …)` is free.
    bits: Vec<u32>,
}

impl SelfTable {
    /// The table of the spheres `a` (moving with joint `a_joint`, or fixed in the world) and `b`
    /// (moving with `b_joint`) whose relative pose depends on `joints` only (revolute,
    /// descendants of `a_joint` on the way to `b_joint`), over the sphere pairs `pairs`
    /// (indices into `a` and `b`). With a [`Sweep`], `joints` leaves out the joint swept
    /// about; the `arm`s still bound the speeds about `joints`, which are the same at every
    /// point of a sphere's circle (lever arms depend on the distance from the joint's origin
    /// only).
    pub fn build(
        chain: &LaneChain,
        joints: Vec<usize>,
        a: (Option<usize>, &[TableSphere]),
        b: (usize, &[TableSphere]),
        pairs: &[(usize, usize)],
        sweep: Sweep,
    ) -> Self {
        let shift = cells_log2(joints.len());
        let per_joint = 1usize << shift;
        let cell_count = 1usize << (shift * joints.len() as u32);
        let width = std::f64::consts::TAU / per_joint as f64;
        let half = (0.5 * width) as f32;
        let mut q = vec![[0.0; LANES]; chain.dof()];
        let mut frames = chain.frames();
        let mut bits = vec![0u32; cell_count.div_ceil(32)];
        let mut posed_a = vec![[LaneF32::default(); 3]; a.1.len()];
        let mut posed_b = vec![[LaneF32::default(); 3]; b.1.len()];
        for first in (0..cell_count).step_by(LANES) {
            for (m, &j) in joints.iter().enumerate() {
                for (l, v) in q[j].iter_mut().enumerate() {
                    let cell = ((first + l) >> (shift * m as u32)) & (per_joint - 1);
                    *v = (cell as f64 + 0.5) * width;
                }
            }
            chain.forward::<LANES, false>(&q, &mut frames);
            let frame_a = a.0.map_or(&LaneFrame::IDENTITY, |j| frames.joint(j));
            let frame_b = frames.joint(b.0);
            // Both bodies' centres, in the frame of the joint swept about when there is one.
            let swept = match sweep {
                Sweep::None => None,
                Sweep::Second => Some(frame_b),
                Sweep::First(j) => Some(frames.joint(j)),
            };
            for (posed, frame, spheres) in
                [(&mut posed_a, frame_a, a.1), (&mut posed_b, frame_b, b.1)]
            {
                for (p, s) in posed.iter_mut().zip(spheres) {
                    *p = frame.point::<false>(&s.centre);
                    if let Some(f) = swept {
                        *p = f.local_point(p);
                    }
                }
            }
            let mut touch = [false; LANES];
            for &(i, j) in pairs {
                let (sa, sb) = (&a.1[i], &b.1[j]);
                let reach = sa.radius + sb.radius + (sa.arm + sb.arm) * half + MARGIN;
                let (pa, pb) = (&posed_a[i], &posed_b[j]);
                let d = match sweep {
                    Sweep::None => [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]],
                    Sweep::Second => to_circle(pa, pb),
                    Sweep::First(_) => to_circle(pb, pa),
                };
                let near = LaneF32::norm2::<false>(&d).lt(LaneF32::splat(reach * reach));
                for (t, n) in touch.iter_mut().zip(near.0) {
                    *t |= n != 0;
                }
            }
            for (l, &t) in touch.iter().enumerate() {
                let cell = first + l;
                if !t && cell < cell_count {
                    bits[cell / 32] |= 1 << (cell % 32);
                }
            }
        }
        Self {
            joints,
            shift,
            bits,
        }
    }

    /// Joints whose cells [`Self::free`] reads.
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// The lanes whose cells are not free (to be tested sphere by sphere); `cells[j][l]` is lane `l`'s cell of joint `j` at
    /// [`FINE_SHIFT`] ([`cells_of`]).
    #[inline(always)]
    pub fn unknown<const N: usize>(&self, cells: &[[u32; N]]) -> LaneMask<N> {
        let coarse = FINE_SHIFT - self.shift;
        let mut index = [0u32; N];
        for (m, &j) in self.joints.iter().enumerate() {
            let s = self.shift * m as u32;
            for (i, &c) in index.iter_mut().zip(&cells[j]) {
                *i |= (c >> coarse) << s;
            }
        }
        #[cfg(target_arch = "x86_64")]
        if N == 16 && has_avx512f() {
            if let Ok(index) = <&[u32; 16]>::try_from(&index[..]) {
                // SAFETY: the CPU has AVX-512F, and every index lies inside the table: it has
                // the table's `shift · joints` bits only (debug builds check it in the call).
                let found = unsafe { gather_bits16(&self.bits, index) };
                return LaneMask(std::array::from_fn(|l| found[l]));
            }
        }
        let mut out = [0i32; N];
        for (o, &i) in out.iter_mut().zip(&index) {
            let word = self.bits[(i / 32) as usize];
            *o = (((word >> (i % 32)) & 1) as i32) - 1;
        }
        LaneMask(out)
    }

    /// Fraction of free cells (decides whether the table is worth its lookups).
    pub fn free_fraction(&self) -> f64 {
        let set: u32 = self.bits.iter().map(|w| w.count_ones()).sum();
        set as f64 / (1u64 << (self.shift * self.joints.len() as u32)) as f64
    }
}

/// What the table search decided for one body pair.
#[derive(Clone, Debug)]
pub enum PairTable {
    /// No table: the pair is tested sphere by sphere.
    None,
    /// Free in every cell: the pair never touches and is not tested.
    Never,
    /// A table of free cells.
    Table(SelfTable),
}

/// First bytes of an encoded table set (format version 1).
const MAGIC: &[u8; 8] = b"ARMKST01";

/// A table set as bytes: [`MAGIC`], the digest of the inputs it was built from, a checksum of
/// the payload, then per pair a tag (0 none, 1 never, 2 table) and, for a table, its joint
/// count, joints and bit words (little-endian `u32`).
pub fn encode(inputs: [u8; 16], pairs: &[PairTable]) -> Vec<u8> {
    let mut payload = Vec::new();
    payload.extend_from_slice(&(pairs.len() as u32).to_le_bytes());
    for pair in pairs {
        match pair {
            PairTable::None => payload.push(0),
            PairTable::Never => payload.push(1),
            PairTable::Table(t) => {
                payload.push(2);
                payload.push(t.joints.len() as u8);
                for &j in &t.joints {
                    payload.extend_from_slice(&(j as u32).to_le_bytes());
                }
                payload.extend_from_slice(&(t.bits.len() as u32).to_le_bytes());
                for w in &t.bits {
                    payload.extend_from_slice(&w.to_le_bytes());
                }
            }
        }
    }
    let mut sum = Digest::new();
    sum.bytes(&payload);
    let mut out = Vec::with_capacity(40 + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&inputs);
    out.extend_from_slice(&sum.value());
    out.extend_from_slice(&payload);
    out
}

/// The table set of [`encode`], for `pair_count` body pairs of a chain of `dof` joints built
/// from inputs with digest `inputs`; `Err` says why the bytes are unusable (another format,
/// other inputs, a checksum mismatch, a malformed table).
pub fn decode(
    bytes: &[u8],
    inputs: [u8; 16],
    pair_count: usize,
    dof: usize,
) -> Result<Vec<PairTable>, String> {
    if bytes.len() < 40 || &bytes[..8] != MAGIC {
        return Err("not a table set of this format".into());
    }
    if bytes[8..24] != inputs {
        return Err("built from another robot geometry".into());
    }
    let payload = &bytes[40..];
    let mut sum = Digest::new();
    sum.bytes(payload);
    if bytes[24..40] != sum.value() {
        return Err("checksum mismatch".into());
    }
    let mut r = Reader(payload);
    let count = r.u32()? as usize;
    if count != pair_count {
        return Err(format!("{count} body pairs, expected {pair_count}"));
    }
    let mut pairs = Vec::with_capacity(count);
    for _ in 0..count {
        pairs.push(match r.u8()? {
            0 => PairTable::None,
            1 => PairTable::Never,
            2 => {
                let n = r.u8()? as usize;
                if n == 0 || n > MAX_JOINTS {
                    return Err(format!("a table over {n} joints"));
                }
                let joints = (0..n)
                    .map(|_| r.u32().map(|j| j as usize))
                    .collect::<Result<Vec<_>, _>>()?;
                if joints.iter().any(|&j| j >= dof) {
                    return Err("a table joint beyond the chain".into());
                }
                let shift = cells_log2(n);
                let words = (1usize << (shift * n as u32)).div_ceil(32);
                if r.u32()? as usize != words {
                    return Err("a table of the wrong size".into());
                }
                let bits = (0..words).map(|_| r.u32()).collect::<Result<Vec<_>, _>>()?;
                PairTable::Table(SelfTable {
                    joints,
                    shift,
                    bits,
                })
            }
            tag => return Err(format!("unknown pair tag {tag}")),
        });
    }
    if !r.0.is_empty() {
        return Err("trailing bytes".into());
    }
    Ok(pairs)
}

/// Little-endian reads off the front of a byte slice.
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        if self.0.len() < n {
            return Err("truncated".into());
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}

/// The offset from `p` to the nearest point of the circle that `c` sweeps about `z`, in the
/// plane through `z` and `p` (its norm is the distance).
#[inline(always)]
fn to_circle<const N: usize>(p: &[LaneF32<N>; 3], c: &[LaneF32<N>; 3]) -> [LaneF32<N>; 3] {
    let rho = (c[0] * c[0] + c[1] * c[1]).sqrt();
    let radial = (p[0] * p[0] + p[1] * p[1]).sqrt();
    [radial - rho, p[2] - c[2], LaneF32::splat(0.0)]
}

/// Whether the CPU has AVX-512F (a cached flag: one load and a predictable branch).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn has_avx512f() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
}

/// The bits `index[l]` of `words` (bit `i % 32` of word `i / 32`) as a lane set: one gather
/// instead of sixteen loads. Every index must lie inside `words`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn gather_bits16(words: &[u32], index: &[u32; 16]) -> [i32; 16] {
    use std::arch::x86_64::*;
    debug_assert!(
        index.iter().all(|&i| ((i / 32) as usize) < words.len()),
        "gathered bit index beyond a table of {} words: {index:?}",
        words.len()
    );
    let index = _mm512_loadu_si512(index.as_ptr().cast());
    let word = _mm512_i32gather_epi32::<4>(_mm512_srli_epi32::<5>(index), words.as_ptr().cast());
    let bit = _mm512_and_si512(index, _mm512_set1_epi32(31));
    let one = _mm512_and_si512(_mm512_srlv_epi32(word, bit), _mm512_set1_epi32(1));
    let mut out = [0i32; 16];
    _mm512_storeu_si512(
        out.as_mut_ptr().cast(),
        _mm512_sub_epi32(one, _mm512_set1_epi32(1)),
    );
    out
}

/// Each lane's cell of the angles `q` [rad] at `n = 2^FINE_SHIFT` cells per period:
/// `⌊q / w⌋ mod n` for the cell width `w = 2π / n` (`|q|` at most [`super::MAX_ANGLE`]). The
/// cell of a coarser table is its top bits, `⌊q / (2ᵏ·w)⌋ = ⌊⌊q / w⌋ / 2ᵏ⌋`.
///
/// In single precision, without a float-to-integer conversion: `q / w − ½` is rounded to an
/// integer by adding `1.5·2²³` (whose mantissa then holds it plus 2²², a multiple of `n`).
/// A lane on a cell boundary may land in either cell, and one within 2⁻⁸ of a cell (6 µrad) of
/// it in the neighbouring one (at |q| = 16 rad: the rounding of `q`, of `scale` and of the
/// product, 6·10⁻⁴, 6·10⁻⁴ and 10⁻³ of a cell), which [`MARGIN`] covers (6 µrad moves a sphere
/// two metres from the joint 12 µm).
#[inline(always)]
pub fn cells_of<const N: usize>(q: &[f64; N], out: &mut [u32; N]) {
    const ROUND: f32 = 12_582_912.0;
    let scale = (1u32 << FINE_SHIFT) as f32 / std::f32::consts::TAU;
    let mask = (1u32 << FINE_SHIFT) - 1;
    for (o, &v) in out.iter_mut().zip(q) {
        *o = (((v as f32) * scale - 0.5) + ROUND).to_bits() & mask;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const LANES: usize = 16;

    #[test]
    fn gathered_lookups_match_plain_bit_reads() {
        // A three-joint table with scrambled bits (a multiplicative hash of the word index),
        // read at scrambled cells, sixteen lanes (gathered) and eight (plain loads) at a time.
        let hash = |i: usize| (i as u32).wrapping_mul(2_654_435_761).rotate_left(7);
        let table = SelfTable {
            joints: vec![0, 2, 3],
            shift: 6,
            bits: (0..(1 << 18) / 32).map(hash).collect(),
        };
        let expected = |cells: &[[u32; 16]], l: usize| {
            let i = table.joints.iter().enumerate().fold(0, |i, (m, &j)| {
                i | (cells[j][l] >> (FINE_SHIFT - table.shift)) << (table.shift * m as u32)
            });
            -i32::from((table.bits[i as usize / 32] >> (i % 32)) & 1 == 0)
        };
        let mut unknown_lanes = 0;
        for k in 0..1000 {
            let cells: Vec<[u32; 16]> = (0..4)
                .map(|j| std::array::from_fn(|l| hash(1 << 20 | (k * 64 + j * 16 + l)) >> 20))
                .collect();
            let wide = table.unknown(&cells);
            for (l, &m) in wide.0.iter().enumerate() {
                assert_eq!(m, expected(&cells, l));
            }
            unknown_lanes += wide.0.iter().filter(|&&m| m != 0).count();
            for half in 0..2 {
                let narrow: Vec<[u32; 8]> = cells
                    .iter()
                    .map(|c| std::array::from_fn(|l| c[8 * half + l]))
                    .collect();
                assert_eq!(table.unknown(&narrow).0, wide.0[8 * half..8 * half + 8]);
            }
        }
        // Both answers occur.
        assert!((4_000..12_000).contains(&unknown_lanes), "{unknown_lanes}");
    }

    /// A set cell is free in exact arithmetic, for a table over every joint between the
    /// bodies and for those with either body swept: spheres on the UR5e's upper arm or
    /// forearm (joints 1, 2) and flange (joint 5, spheres off its axis), random
    /// configurations posed in `f64`. Both answers occur, and the contacts found all lie in
    /// unset cells.
    #[test]
    fn set_cells_are_free_in_exact_arithmetic() {
        use armkit::kinematics::forward_kinematics;
        use armkit::model::presets;
        use armkit::Data;
        use nalgebra::Vector3;
        let model = presets::preset("ur5e").unwrap();
        let chain = LaneChain::new(&model);
        let dof = chain.dof();
        let on_arm = [
            (Vector3::new(0.0, 0.0, 0.14), 0.06),
            (Vector3::new(-0.2, 0.0, 0.14), 0.06),
        ];
        let on_flange = [
            (Vector3::new(0.04, 0.0, 0.05), 0.03),
            (Vector3::new(0.0, -0.05, 0.12), 0.04),
        ];
        // On the forearm (joint 2) about the wrist's first joint (joint 3), to be swept about it.
        let wrist = model.joints[3].placement.translation;
        let at_wrist = [
            (wrist + Vector3::new(0.03, 0.0, 0.0), 0.05),
            (wrist + Vector3::new(0.0, 0.04, 0.03), 0.04),
        ];
        let spheres = |joint: usize, list: &[(Vector3<f64>, f64)], over: &[usize]| {
            let mut arms = vec![0.0; dof];
            list.iter()
                .map(|(p, r)| {
                    let c = chain.to_turned(joint, p);
                    chain.lever_arms(joint, &c, &mut arms);
                    TableSphere {
                        centre: [c.x as f32, c.y as f32, c.z as f32],
                        radius: *r as f32,
                        arm: over.iter().map(|&k| arms[k]).sum::<f64>() as f32,
                    }
                })
                .collect::<Vec<_>>()
        };
        let pairs: Vec<(usize, usize)> = (0..2).flat_map(|i| (0..2).map(move |j| (i, j))).collect();
        let mut data = Data::new(&model);
        let mut sampler = crate::state_space::Sampler::new(7);
        // Wrist 3 (joint 5) against the upper arm (joint 1): joints 2..=4, the flange swept;
        // against the forearm (joint 2): joints 3..=5, or 4..=5 with the forearm's wrist end
        // swept about joint 3.
        for (a_joint, on_a, joints, sweep) in [
            (1, &on_arm, vec![4, 3, 2], Sweep::Second),
            (2, &on_arm, vec![5, 4, 3], Sweep::None),
            (2, &at_wrist, vec![5, 4], Sweep::First(3)),
        ] {
            let a = spheres(a_joint, on_a, &joints);
            let b = spheres(5, &on_flange, &joints);
            let table =
                SelfTable::build(&chain, joints, (Some(a_joint), &a), (5, &b), &pairs, sweep);
            let (mut free, mut contacts) = (0, 0);
            for _ in 0..4000 {
                let mut q = vec![0.0; dof];
                for v in q.iter_mut().skip(a_joint + 1) {
                    *v = (sampler.unit() - 0.5) * 4.0 * std::f64::consts::PI;
                }
                let cells: Vec<[u32; 16]> = q
                    .iter()
                    .map(|&v| {
                        let mut c = [0; 16];
                        cells_of(&[v; 16], &mut c);
                        c
                    })
                    .collect();
                let set = table.unknown(&cells).0[0] == 0;
                let placements = forward_kinematics(&model, &mut data, &q).unwrap();
                let touch = on_a.iter().any(|(pa, ra)| {
                    on_flange.iter().any(|(pb, rb)| {
                        let wa = placements[a_joint].transform_point(pa);
                        let wb = placements[5].transform_point(pb);
                        (wa - wb).norm() <= ra + rb
                    })
                });
                assert!(!(set && touch), "{q:?} touches in a set cell ({sweep:?})");
                free += usize::from(set);
                contacts += usize::from(touch);
            }
            assert!(
                free > 1000 && contacts > 20,
                "{sweep:?}: {free} free, {contacts} contacts"
            );
        }
    }

    #[test]
    fn cells_are_floors_of_the_angle_over_the_width_modulo_a_period() {
        let n = 1i64 << FINE_SHIFT;
        let w = std::f64::consts::TAU / n as f64;
        let mut q = [0.0; LANES];
        let mut out = [0; LANES];
        let mut worst: f64 = 0.0;
        for k in 0..40_000 {
            for (l, v) in q.iter_mut().enumerate() {
                *v = -16.0 + 32.0 * ((k * LANES + l) as f64 * 0.618_033_988_749).fract();
            }
            cells_of(&q, &mut out);
            for (&v, &c) in q.iter().zip(&out) {
                let exact = (v / w).floor() as i64;
                assert!(c < n as u32);
                // The cell found is the exact one, or a neighbour that `v` is within
                // 2⁻⁸ of a cell of.
                let off = (c as i64 - exact).rem_euclid(n);
                let beyond = match off {
                    0 => 0.0,
                    1 => (exact + 1) as f64 - v / w,
                    o if o == n - 1 => v / w - exact as f64,
                    _ => panic!("{v} in cell {c}, not {exact} mod {n}"),
                };
                worst = worst.max(beyond);
            }
        }
        assert!(worst < 1.0 / 256.0, "{worst}");
    }
}
