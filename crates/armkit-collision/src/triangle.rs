//! Exact triangle–triangle intersection and distance (the leaves of mesh–mesh queries).

use nalgebra::{Point3, Vector3};

type P = Point3<f64>;

/// Closest point to `p` on triangle `abc` (Ericson, Real-Time Collision Detection, 5.1.5).
pub(crate) fn closest_on_triangle(p: &P, a: &P, b: &P, c: &P) -> P {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
}

/// Closest points between segments `p1q1` and `p2q2` (Ericson 5.1.9).
pub(crate) fn closest_segment_segment(p1: &P, q1: &P, p2: &P, q2: &P) -> (P, P) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let eps = 1e-300;
    let (s, t);
    if a <= eps && e <= eps {
        return (*p1, *p2);
    }
    if a <= eps {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= eps {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// Point where segment `pq` crosses triangle `abc`, if it does (both sides count).
fn segment_triangle(p: &P, q: &P, a: &P, b: &P, c: &P) -> Option<P> {
    segment_triangle_one_sided(p, q, a, b, c).or_else(|| segment_triangle_one_sided(q, p, a, b, c))
}

/// Ericson 5.3.6: segment `pq` entering triangle `abc` from its front side.
fn segment_triangle_one_sided(p: &P, q: &P, a: &P, b: &P, c: &P) -> Option<P> {
    let ab = b - a;
    let ac = c - a;
    let qp = p - q;
    let n = ab.cross(&ac);
    let d = qp.dot(&n);
    if d <= 0.0 {
        return None; // parallel (handled by the coplanar path) or entering from the back
    }
    let ap = p - a;
    let t = ap.dot(&n);
    if t < 0.0 || t > d {
        return None;
    }
    let e = qp.cross(&ap);
    let v = ac.dot(&e);
    if v < 0.0 || v > d {
        return None;
    }
    let w = -ab.dot(&e);
    if w < 0.0 || v + w > d {
        return None;
    }
    Some(p + (q - p) * (t / d))
}

/// Whether two triangles are (nearly) coplanar and share a plane.
fn coplanar(ta: &[P; 3], tb: &[P; 3]) -> bool {
    let n: Vector3<f64> = (ta[1] - ta[0]).cross(&(ta[2] - ta[0]));
    let nn = n.norm();
    if nn == 0.0 {
        return true;
    }
    let scale = (ta[1] - ta[0])
        .norm()
        .max((tb[1] - tb[0]).norm())
        .max(1e-300);
    tb.iter()
        .all(|p| (n.dot(&(p - ta[0])) / nn).abs() <= 1e-12 * scale)
}

/// Signed distances of `tb`'s corners to `ta`'s plane, scaled by |normal| (not normalised).
#[inline]
fn plane_sides(ta: &[P; 3], tb: &[P; 3]) -> (Vector3<f64>, [f64; 3]) {
    let n = (ta[1] - ta[0]).cross(&(ta[2] - ta[0]));
    (
        n,
        [
            n.dot(&(tb[0] - ta[0])),
            n.dot(&(tb[1] - ta[0])),
            n.dot(&(tb[2] - ta[0])),
        ],
    )
}

/// Whether all three values are strictly on one side of zero.
#[inline]
fn one_side(s: &[f64; 3]) -> bool {
    (s[0] > 0.0 && s[1] > 0.0 && s[2] > 0.0) || (s[0] < 0.0 && s[1] < 0.0 && s[2] < 0.0)
}

/// A point where the triangles touch, if they do.
pub(crate) fn intersection_point(ta: &[P; 3], tb: &[P; 3]) -> Option<P> {
    // Möller's early rejection: one triangle strictly on one side of the other's plane.
    if one_side(&plane_sides(ta, tb).1) || one_side(&plane_sides(tb, ta).1) {
        return None;
    }
    for i in 0..3 {
        let (p, q) = (&ta[i], &ta[(i + 1) % 3]);
        if let Some(x) = segment_triangle(p, q, &tb[0], &tb[1], &tb[2]) {
            return Some(x);
        }
        let (p, q) = (&tb[i], &tb[(i + 1) % 3]);
        if let Some(x) = segment_triangle(p, q, &ta[0], &ta[1], &ta[2]) {
            return Some(x);
        }
    }
    if coplanar(ta, tb) {
        let (d, pa, _) = separated_distance(ta, tb);
        if d <= 0.0 {
            return Some(pa);
        }
    }
    None
}

/// Distance between two triangles that do not cross, with the closest points: the minimum over
/// the 6 vertex–triangle and 9 edge–edge pairs.
fn separated_distance(ta: &[P; 3], tb: &[P; 3]) -> (f64, P, P) {
    let mut best = (f64::INFINITY, ta[0], tb[0]);
    let mut consider = |pa: P, pb: P| {
        let d2 = (pa - pb).norm_squared();
        if d2 < best.0 {
            best = (d2, pa, pb);
        }
    };
    for i in 0..3 {
        consider(ta[i], closest_on_triangle(&ta[i], &tb[0], &tb[1], &tb[2]));
        consider(closest_on_triangle(&tb[i], &ta[0], &ta[1], &ta[2]), tb[i]);
        for j in 0..3 {
            let (pa, pb) =
                closest_segment_segment(&ta[i], &ta[(i + 1) % 3], &tb[j], &tb[(j + 1) % 3]);
            consider(pa, pb);
        }
    }
    (best.0.sqrt(), best.1, best.2)
}

/// Distance between two triangles with the closest points (0 and a shared point when they
/// touch or cross), or `None` when it is provably at least `best`.
pub(crate) fn distance_below(ta: &[P; 3], tb: &[P; 3], best: f64) -> Option<(f64, P, P)> {
    // One triangle on one side of the other's plane: the plane distance of its nearest corner
    // bounds the distance from below (and rules out crossing).
    for (x, y) in [(ta, tb), (tb, ta)] {
        let (n, s) = plane_sides(x, y);
        if one_side(&s) {
            let lb = s[0].abs().min(s[1].abs()).min(s[2].abs()) / n.norm();
            if lb >= best {
                return None;
            }
            break;
        }
    }
    let r = match edge_face_distance(ta, tb) {
        Some(r) => r,
        None => match intersection_point(ta, tb) {
            Some(x) => (0.0, x, x),
            None => separated_distance(ta, tb),
        },
    };
    (r.0 < best).then_some(r)
}

/// Triangle–triangle distance after Larsen et al.'s PQP `TriDist` (Larsen, Gottschalk, Lin &
/// Manocha 1999): the 9 edge pairs, each closest pair accepted at once when the two
/// triangles lie on either side of the slab between the closest points; then the vertex–face
/// cases (a triangle wholly on one side of the other's plane, its nearest corner projecting
/// inside). Returns the distance and the closest points on `s` and `t`, or `None` when no
/// separation was shown (the triangles intersect).
fn edge_face_distance(s: &[P; 3], t: &[P; 3]) -> Option<(f64, P, P)> {
    let mut best = (f64::INFINITY, s[0], t[0]);
    let mut disjoint = false;
    for i in 0..3 {
        for j in 0..3 {
            let (x, y) = closest_segment_segment(&s[i], &s[(i + 1) % 3], &t[j], &t[(j + 1) % 3]);
            let v = y - x;
            let dd = v.norm_squared();
            if dd <= best.0 {
                best = (dd, x, y);
                // The third corners on the far sides of the planes through x and y normal to v
                // prove (x, y) closest.
                let a = (s[(i + 2) % 3] - x).dot(&v);
                let b = (t[(j + 2) % 3] - y).dot(&v);
                if a <= 0.0 && b >= 0.0 {
                    return Some((dd.sqrt(), x, y));
                }
                if dd - a.max(0.0) + b.min(0.0) > 0.0 {
                    disjoint = true;
                }
            }
        }
    }
    for (first, (p, q)) in [(true, (s, t)), (false, (t, s))] {
        let (n, side) = plane_sides(p, q);
        if !one_side(&side) {
            continue;
        }
        disjoint = true;
        if let Some((d, on_p, corner)) = corner_over_face(p, q, &n, &side) {
            return Some(if first {
                (d, on_p, corner)
            } else {
                (d, corner, on_p)
            });
        }
    }
    disjoint.then(|| (best.0.sqrt(), best.1, best.2))
}

/// Triangle `q` lying strictly on one side of triangle `p`'s plane (normal `n`, `side` from
/// [`plane_sides`]): if its corner nearest that plane projects inside `p`, the distance, the
/// projection (on `p`) and the corner.
fn corner_over_face(
    p: &[P; 3],
    q: &[P; 3],
    n: &Vector3<f64>,
    side: &[f64; 3],
) -> Option<(f64, P, P)> {
    let nn = n.norm_squared();
    if nn <= 1e-300 {
        return None;
    }
    let k = (0..3).min_by(|&a, &b| side[a].abs().total_cmp(&side[b].abs()))?;
    let c = q[k];
    for e in 0..3 {
        let edge = p[(e + 1) % 3] - p[e];
        if n.cross(&edge).dot(&(c - p[e])) <= 0.0 {
            return None;
        }
    }
    let on_p = c - n * (side[k] / nn);
    Some(((c - on_p).norm(), on_p, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_triangles_at_known_gap() {
        let a = [
            P::new(0.0, 0.0, 0.0),
            P::new(1.0, 0.0, 0.0),
            P::new(0.0, 1.0, 0.0),
        ];
        let b = [
            P::new(0.0, 0.0, 0.5),
            P::new(1.0, 0.0, 0.5),
            P::new(0.0, 1.0, 0.5),
        ];
        assert!((distance_below(&a, &b, f64::INFINITY).unwrap().0 - 0.5).abs() < 1e-15);
        assert!(distance_below(&a, &b, 0.4).is_none());
        assert!(intersection_point(&a, &b).is_none());
    }

    #[test]
    fn crossing_and_coplanar_overlap() {
        let a = [
            P::new(0.0, 0.0, 0.0),
            P::new(1.0, 0.0, 0.0),
            P::new(0.0, 1.0, 0.0),
        ];
        let b = [
            P::new(0.2, 0.2, -1.0),
            P::new(0.2, 0.2, 1.0),
            P::new(2.0, 2.0, 0.0),
        ];
        assert!(intersection_point(&a, &b).is_some());
        let c = [
            P::new(0.1, 0.1, 0.0),
            P::new(0.3, 0.1, 0.0),
            P::new(0.1, 0.3, 0.0),
        ];
        assert!(intersection_point(&a, &c).is_some());
    }

    /// The early-exit distance agrees with the minimum over all 15 feature pairs on random
    /// triangle pairs, and its closest points are that far apart.
    #[test]
    fn early_exit_distance_matches_all_features() {
        let mut s = 88172645463325252u64;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut tri = |offset: f64| {
            let c = Vector3::new(rnd(), rnd(), rnd()) * offset;
            [0; 3].map(|_| P::from(c + Vector3::new(rnd(), rnd(), rnd())))
        };
        for k in 0..20_000 {
            let (a, b) = (tri(0.0), tri(if k % 2 == 0 { 1.0 } else { 2.5 }));
            let (d, p, q) = distance_below(&a, &b, f64::INFINITY).unwrap();
            if intersection_point(&a, &b).is_some() {
                assert_eq!(d, 0.0);
            } else {
                let full = separated_distance(&a, &b).0;
                assert!((d - full).abs() <= 1e-12, "{d} vs {full}");
                assert!(((p - q).norm() - d).abs() <= 1e-12);
            }
        }
    }

    #[test]
    fn skew_edges() {
        // Edge x-axis at z=0 vs edge along y at x=0.5, z=1: distance 1.
        let a = [
            P::new(0.0, 0.0, 0.0),
            P::new(1.0, 0.0, 0.0),
            P::new(0.5, -1.0, -1.0),
        ];
        let b = [
            P::new(0.5, -1.0, 1.0),
            P::new(0.5, 1.0, 1.0),
            P::new(0.5, 0.0, 3.0),
        ];
        assert!((distance_below(&a, &b, f64::INFINITY).unwrap().0 - 1.0).abs() < 1e-12);
    }
}
