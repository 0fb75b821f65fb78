//! Real roots of `a t² + b t + c = 0`, `a > 0`: the textbook formula and the stable one.

use super::real::Real;

/// The textbook roots `(-b ∓ √(b² - 4ac)) / 2a` (the notes' sphere formula), ascending.
/// Loses the smaller-magnitude root to cancellation when `b² ≫ |4ac|`.
pub fn naive_roots<T: Real>(a: T, b: T, c: T) -> Option<(T, T)> {
    let two = T::ONE + T::ONE;
    let disc = b * b - two * two * a * c;
    if disc < T::ZERO {
        return None;
    }
    let d = disc.sqrt();
    Some(((-b - d) / (two * a), (-b + d) / (two * a)))
}

/// The stable roots, ascending, given `b/2` and the quarter discriminant `(b/2)² - ac` (computed
/// by the caller, who may know a more accurate form, e.g. the sphere's `r² - |f - (f·d)d|²`).
/// `q = -(b/2 + sign(b)·√((b/2)² - ac))` never cancels; the roots are `q/a` and `c/q`
/// (Press et al., Numerical Recipes §5.6; Haines et al. 2019).
pub fn stable_roots<T: Real>(a: T, half_b: T, quarter_disc: T, c: T) -> Option<(T, T)> {
    if quarter_disc < T::ZERO {
        return None;
    }
    let root = quarter_disc.sqrt();
    let q = if half_b < T::ZERO { root - half_b } else { -(half_b + root) };
    if q == T::ZERO {
        // b = 0 and Δ = 0, hence c = 0: the double root 0.
        return Some((T::ZERO, T::ZERO));
    }
    let (r0, r1) = (q / a, c / q);
    Some(if r0 <= r1 { (r0, r1) } else { (r1, r0) })
}
