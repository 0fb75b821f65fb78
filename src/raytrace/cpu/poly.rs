//! Real roots of low-degree polynomials in an interval: isolate monotonic intervals with the
//! roots of the derivative (found recursively), then bracketed Newton on every interval whose
//! ends differ in sign (Yuksel 2022, "High-Performance Polynomial Root Finding for Graphics",
//! Proc. ACM CGIT 5(3)). Every root found is bracketed, so it cannot be a ghost of cancellation
//! the way a closed-form solution's can; a double root that touches zero without a sign change
//! (a ray exactly tangent to the silhouette) may be missed, which is measure-zero.

/// The highest degree handled (the torus quartic).
pub const MAX_DEGREE: usize = 4;

/// `Σ c[i] xⁱ` by Horner's rule; `c` is in ascending powers.
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// `(p(x), p'(x))` together (Horner on both).
fn eval_with_derivative(c: &[f64], x: f64) -> (f64, f64) {
    c.iter().rev().fold((0.0, 0.0), |(p, dp), &ci| (p * x + ci, dp * x + p))
}

/// The root of `p` in the bracket `[a, b]` with `p(a)`, `p(b)` of opposite signs: Newton steps,
/// replaced by bisection whenever a step would leave the bracket, which shrinks every iteration.
fn bracketed_newton(c: &[f64], mut a: f64, mut b: f64) -> f64 {
    let a_negative = eval(c, a) < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..100 {
        let (p, dp) = eval_with_derivative(c, x);
        if p == 0.0 {
            return x;
        }
        // Keep the invariant p(a) and p(b) of opposite sign.
        if (p < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let newton = x - p / dp;
        let next = if newton > a && newton < b { newton } else { 0.5 * (a + b) };
        // Converged: the step is below an ulp of the bracket's scale.
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(a.abs()).max(b.abs()) || b <= a {
            return next;
        }
        x = next;
    }
    x
}

/// The real roots of `Σ c[i] xⁱ` (ascending powers, degree ≤ [`MAX_DEGREE`]) in `[lo, hi]`,
/// ascending, written to `out`; returns how many. Zero leading coefficients are dropped.
pub fn roots_in(c: &[f64], lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
    let degree = match c.iter().rposition(|&ci| ci != 0.0) {
        Some(d) => d,
        None => return 0,
    };
    assert!(degree <= MAX_DEGREE, "degree {degree} > {MAX_DEGREE}");
    let c = &c[..=degree];
    if degree == 0 {
        return 0;
    }
    if degree == 1 {
        let x = -c[0] / c[1];
        out[0] = x;
        return (x >= lo && x <= hi) as usize;
    }
    // Roots of the derivative split [lo, hi] into intervals where p is monotonic: each holds at
    // most one root, exactly one if p changes sign over it.
    let mut dc = [0.0; MAX_DEGREE];
    for i in 1..=degree {
        dc[i - 1] = i as f64 * c[i];
    }
    let mut crit = [0.0; MAX_DEGREE];
    let ncrit = roots_in(&dc[..degree], lo, hi, &mut crit);
    let mut ends = [lo; MAX_DEGREE + 1];
    ends[1..=ncrit].copy_from_slice(&crit[..ncrit]);
    ends[ncrit + 1] = hi;
    let mut n = 0;
    for w in ends[..ncrit + 2].windows(2) {
        let (a, b) = (w[0], w[1]);
        let (pa, pb) = (eval(c, a), eval(c, b));
        let root = if pa == 0.0 {
            Some(a)
        } else if pb == 0.0 {
            // Taken by the next interval as its `a`, unless this is the last one.
            (b == hi).then_some(b)
        } else {
            ((pa < 0.0) != (pb < 0.0)).then(|| bracketed_newton(c, a, b))
        };
        if let Some(x) = root {
            if n == 0 || out[n - 1] != x {
                out[n] = x;
                n += 1;
            }
        }
    }
    n
}
