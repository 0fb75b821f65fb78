//! Colour differences between two CIELAB colours: ΔE*ab (CIE 1976) and CIEDE2000.

/// ΔE*76: the Euclidean distance in L*a*b*.
pub fn delta_e_76(lab1: [f64; 3], lab2: [f64; 3]) -> f64 {
    (0..3).map(|k| (lab1[k] - lab2[k]).powi(2)).sum::<f64>().sqrt()
}

/// Parametric weights of CIEDE2000 (all 1 under the reference conditions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ciede2000Weights {
    pub k_l: f64,
    pub k_c: f64,
    pub k_h: f64,
}

impl Default for Ciede2000Weights {
    fn default() -> Self {
        Self { k_l: 1.0, k_c: 1.0, k_h: 1.0 }
    }
}

/// CIEDE2000 with kL = kC = kH = 1.
pub fn ciede2000(lab1: [f64; 3], lab2: [f64; 3]) -> f64 {
    ciede2000_weighted(lab1, lab2, Ciede2000Weights::default())
}

/// Hue differences within this many degrees of 180° count as exactly 180°: the formula
/// branches there, and Sharma's pair 14 lands on it exactly in real arithmetic, so in
/// floating point the branch would hang on the last bit of `atan2` (colour-science's
/// numpy version gets 180.00000000000003° and the wrong 4.7461 for it).
const HUE_BRANCH_TOLERANCE_DEG: f64 = 1e-9;

/// CIEDE2000 (CIE 142-2001), following the equations and implementation notes of
/// Sharma, Wu & Dalal (2005), "The CIEDE2000 color-difference formula: implementation
/// notes, supplementary test data, and mathematical observations", Color Res. Appl. 30(1).
pub fn ciede2000_weighted(lab1: [f64; 3], lab2: [f64; 3], w: Ciede2000Weights) -> f64 {
    let pow7 = |c: f64| c.powi(7);
    let chroma = |lab: [f64; 3]| lab[1].hypot(lab[2]);
    let c_bar = (chroma(lab1) + chroma(lab2)) / 2.0;
    // Eq. 2-4: rescale a* so that near-neutral colours get more hue weight.
    let g = 0.5 * (1.0 - (pow7(c_bar) / (pow7(c_bar) + pow7(25.0))).sqrt());
    let prime = |lab: [f64; 3]| {
        let a = (1.0 + g) * lab[1];
        let c = a.hypot(lab[2]);
        // Eq. 7: hue is 0 when a′ = b = 0.
        let h = if c == 0.0 { 0.0 } else { lab[2].atan2(a).to_degrees().rem_euclid(360.0) };
        (c, h)
    };
    let ((c1, h1), (c2, h2)) = (prime(lab1), prime(lab2));
    let opposite = |d: f64| d.abs() > 180.0 + HUE_BRANCH_TOLERANCE_DEG;

    // Eq. 8-11: differences.
    let dl = lab2[0] - lab1[0];
    let dc = c2 - c1;
    let dh_angle = if c1 * c2 == 0.0 {
        0.0
    } else if !opposite(h2 - h1) {
        h2 - h1
    } else if h2 - h1 > 180.0 {
        h2 - h1 - 360.0
    } else {
        h2 - h1 + 360.0
    };
    let dh = 2.0 * (c1 * c2).sqrt() * (dh_angle.to_radians() / 2.0).sin();

    // Eq. 12-14: means.
    let l_bar = (lab1[0] + lab2[0]) / 2.0;
    let c_bar_p = (c1 + c2) / 2.0;
    let h_bar = if c1 * c2 == 0.0 {
        h1 + h2
    } else if !opposite(h1 - h2) {
        (h1 + h2) / 2.0
    } else if h1 + h2 < 360.0 {
        (h1 + h2 + 360.0) / 2.0
    } else {
        (h1 + h2 - 360.0) / 2.0
    };

    // Eq. 15-22: weighting functions and the rotation term.
    let cosd = |deg: f64| deg.to_radians().cos();
    let t = 1.0 - 0.17 * cosd(h_bar - 30.0) + 0.24 * cosd(2.0 * h_bar) + 0.32 * cosd(3.0 * h_bar + 6.0)
        - 0.20 * cosd(4.0 * h_bar - 63.0);
    let d_theta = 30.0 * (-((h_bar - 275.0) / 25.0).powi(2)).exp();
    let r_c = 2.0 * (pow7(c_bar_p) / (pow7(c_bar_p) + pow7(25.0))).sqrt();
    let s_l = 1.0 + 0.015 * (l_bar - 50.0).powi(2) / (20.0 + (l_bar - 50.0).powi(2)).sqrt();
    let s_c = 1.0 + 0.045 * c_bar_p;
    let s_h = 1.0 + 0.015 * c_bar_p * t;
    let r_t = -(2.0 * d_theta).to_radians().sin() * r_c;

    let (tl, tc, th) = (dl / (w.k_l * s_l), dc / (w.k_c * s_c), dh / (w.k_h * s_h));
    (tl * tl + tc * tc + th * th + r_t * tc * th).sqrt()
}
