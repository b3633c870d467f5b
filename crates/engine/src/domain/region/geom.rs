//! Small vector helpers shared by the region shapes: dot and cross products and
//! the distance from a point to a segment (2D) or a triangle (3D).
//!
//! The triangle distance takes the closest point by the Voronoi regions of the
//! triangle's corners, edges and face (C. Ericson, *Real-Time Collision
//! Detection*, 2005, section 5.1.5); a degenerate triangle (zero area) falls
//! back to its three edges.

/// A point or vector in 3D.
pub type V3 = [f64; 3];

/// `a - b`.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a . b`.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a x b`.
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a + s b`.
fn add_scaled(a: V3, s: f64, b: V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// Euclidean length of `a`.
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Distance from `p` to the segment `a`-`b` in 3D (a point when `a == b`).
pub fn segment_distance(p: V3, a: V3, b: V3) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(p, add_scaled(a, t, ab)))
}

/// Distance from `p` to the segment `a`-`b` in 2D.
pub fn segment_distance_2d(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    segment_distance([p[0], p[1], 0.0], [a[0], a[1], 0.0], [b[0], b[1], 0.0])
}

/// Distance from `p` to the (closed) triangle `a b c`.
pub fn triangle_distance(p: V3, a: V3, b: V3, c: V3) -> f64 {
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return norm(ap);
    }
    let bp = sub(p, b);
    let (d3, d4) = (dot(ab, bp), dot(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return norm(bp);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return segment_distance(p, a, b);
    }
    let cp = sub(p, c);
    let (d5, d6) = (dot(ab, cp), dot(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return norm(cp);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return segment_distance(p, a, c);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return segment_distance(p, b, c);
    }
    let sum = va + vb + vc;
    if sum <= 0.0 || !sum.is_finite() {
        let e = segment_distance(p, a, b).min(segment_distance(p, b, c));
        return e.min(segment_distance(p, a, c));
    }
    let q = add_scaled(add_scaled(a, vb / sum, ab), vc / sum, ac);
    norm(sub(p, q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_distance_by_region() {
        let (a, b, c) = ([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        let d = |p: V3| triangle_distance(p, a, b, c);
        assert_eq!(d([0.5, 0.5, 3.0]), 3.0); // over the face
        assert_eq!(d([-3.0, -4.0, 0.0]), 5.0); // corner a
        assert_eq!(d([5.0, -4.0, 0.0]), 5.0); // corner b
        assert_eq!(d([1.0, -2.0, 0.0]), 2.0); // edge ab
        assert_eq!(d([-2.0, 1.0, 0.0]), 2.0); // edge ac
        assert!((d([2.0, 2.0, 0.0]) - 2f64.sqrt()).abs() < 1e-15); // edge bc
        let flat = triangle_distance([0.0, 1.0, 0.0], a, b, [1.0, 0.0, 0.0]);
        assert_eq!(flat, 1.0);
        assert_eq!(segment_distance_2d([3.0, 4.0], [0.0, 0.0], [0.0, 0.0]), 5.0);
    }
}
