//! Colour-vision deficiency simulation by the physiologically based model of
//! Machado, Oliveira & Fernandes (2009), "A physiologically-based model for simulation of
//! color vision deficiency", IEEE TVCG 15(6):1291–1298.
//!
//! The model covers both causes the notes describe: an anomalous trichromat has one cone
//! class whose sensitivity is shifted towards another (severity 0..1 is the fraction of the
//! largest shift, 20 nm for the L or M cone); the paper takes severity 1 as the dichromat
//! (protanopia, deuteranopia; tritanopia likewise for the S cone). The authors publish the
//! resulting linear-RGB matrices at severities 0, 0.1, ..., 1; intermediate severities
//! interpolate them linearly (as colour-science does). The matrices act on LINEAR RGB.
//! The table below was transcribed from colour-science 0.4.7 (BSD-3-Clause),
//! `colour/blindness/datasets/machado2010.py`, which reproduces the authors' published
//! matrices to 6 decimals. The tritan matrices are the least validated part of the model:
//! the paper's evaluation is with protan and deutan observers.

use std::str::FromStr;

use super::matrix::{lerp, mul_vec, Mat3};
use super::names::{find_by_name, name_of};
use super::ColourError;

/// Which cone class is missing (…opia) or shifted (…omaly).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CvdKind {
    Protanopia,
    Deuteranopia,
    Tritanopia,
    Protanomaly,
    Deuteranomaly,
    Tritanomaly,
}

impl CvdKind {
    /// All kinds with the names [`Cvd::from_str`] accepts.
    pub const ALL: [(CvdKind, &'static str); 6] = [
        (CvdKind::Protanopia, "protanopia"),
        (CvdKind::Deuteranopia, "deuteranopia"),
        (CvdKind::Tritanopia, "tritanopia"),
        (CvdKind::Protanomaly, "protanomaly"),
        (CvdKind::Deuteranomaly, "deuteranomaly"),
        (CvdKind::Tritanomaly, "tritanomaly"),
    ];

    /// The lower-case name.
    pub fn name(self) -> &'static str {
        name_of(&Self::ALL, &self)
    }

    /// The anomaly whose severity-1 limit this kind is (itself for an anomaly), and the
    /// row of [`MACHADO_2009`] it uses.
    fn table_row(self) -> usize {
        match self {
            CvdKind::Protanopia | CvdKind::Protanomaly => 0,
            CvdKind::Deuteranopia | CvdKind::Deuteranomaly => 1,
            CvdKind::Tritanopia | CvdKind::Tritanomaly => 2,
        }
    }

    /// Whether this is a dichromacy (a missing cone class, severity fixed at 1).
    pub fn is_dichromacy(self) -> bool {
        matches!(self, CvdKind::Protanopia | CvdKind::Deuteranopia | CvdKind::Tritanopia)
    }

    fn anomaly(self) -> CvdKind {
        [CvdKind::Protanomaly, CvdKind::Deuteranomaly, CvdKind::Tritanomaly][self.table_row()]
    }
}

/// A simulated observer: the kind of deficiency and its severity in 0..=1
/// (always 1 for the dichromacies).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cvd {
    pub kind: CvdKind,
    pub severity: f64,
}

impl Cvd {
    /// The linear-RGB simulation matrix; severities outside 0..=1 are clamped.
    pub fn matrix(&self) -> Mat3 {
        let table = &MACHADO_2009[self.kind.table_row()];
        let s = if self.kind.is_dichromacy() {
            1.0
        } else if self.severity.is_nan() {
            0.0
        } else {
            self.severity.clamp(0.0, 1.0)
        };
        let pos = s * 10.0;
        let i = (pos.floor() as usize).min(9);
        lerp(&table[i], &table[i + 1], pos - i as f64)
    }

    /// How `rgb` (LINEAR sRGB) looks to this observer, in linear sRGB. The result can leave
    /// 0..1 slightly for saturated inputs; callers that display it should clip.
    pub fn simulate_linear(&self, rgb: [f64; 3]) -> [f64; 3] {
        mul_vec(&self.matrix(), rgb)
    }
}

/// Parses `KIND` or `KIND:SEVERITY`, e.g. `deuteranopia`, `protanomaly:0.6`. An anomaly
/// without a severity is taken at 1 (its dichromat limit); a dichromacy takes no severity.
impl FromStr for Cvd {
    type Err = ColourError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, severity) = match s.split_once(':') {
            Some((n, sev)) => (n.trim(), Some(sev.trim())),
            None => (s.trim(), None),
        };
        let kind = find_by_name(&CvdKind::ALL, name).ok_or_else(|| ColourError::UnknownCvd(name.to_string()))?;
        let severity = match severity {
            None => 1.0,
            Some(_) if kind.is_dichromacy() => {
                return Err(ColourError::SeverityOnDichromat(
                    kind.name().to_string(),
                    kind.anomaly().name().to_string(),
                ))
            }
            Some(text) => match text.parse::<f64>() {
                Ok(v) if (0.0..=1.0).contains(&v) => v,
                _ => return Err(ColourError::InvalidSeverity(text.to_string())),
            },
        };
        Ok(Cvd { kind, severity })
    }
}

/// Machado et al. (2009) simulation matrices for linear RGB: `[kind][severity×10]`, kinds
/// protan, deutan, tritan.
#[rustfmt::skip]
pub const MACHADO_2009: [[Mat3; 11]; 3] = [
    // Protanomaly, severity 0.0, 0.1, ..., 1.0
    [
        [[ 1.000000,  0.000000,  0.000000], [ 0.000000,  1.000000,  0.000000], [ 0.000000,  0.000000,  1.000000]],
        [[ 0.856167,  0.182038, -0.038205], [ 0.029342,  0.955115,  0.015544], [-0.002880, -0.001563,  1.004443]],
        [[ 0.734766,  0.334872, -0.069637], [ 0.051840,  0.919198,  0.028963], [-0.004928, -0.004209,  1.009137]],
        [[ 0.630323,  0.465641, -0.095964], [ 0.069181,  0.890046,  0.040773], [-0.006308, -0.007724,  1.014032]],
        [[ 0.539009,  0.579343, -0.118352], [ 0.082546,  0.866121,  0.051332], [-0.007136, -0.011959,  1.019095]],
        [[ 0.458064,  0.679578, -0.137642], [ 0.092785,  0.846313,  0.060902], [-0.007494, -0.016807,  1.024301]],
        [[ 0.385450,  0.769005, -0.154455], [ 0.100526,  0.829802,  0.069673], [-0.007442, -0.022190,  1.029632]],
        [[ 0.319627,  0.849633, -0.169261], [ 0.106241,  0.815969,  0.077790], [-0.007025, -0.028051,  1.035076]],
        [[ 0.259411,  0.923008, -0.182420], [ 0.110296,  0.804340,  0.085364], [-0.006276, -0.034346,  1.040622]],
        [[ 0.203876,  0.990338, -0.194214], [ 0.112975,  0.794542,  0.092483], [-0.005222, -0.041043,  1.046265]],
        [[ 0.152286,  1.052583, -0.204868], [ 0.114503,  0.786281,  0.099216], [-0.003882, -0.048116,  1.051998]],
    ],
    // Deuteranomaly, severity 0.0, 0.1, ..., 1.0
    [
        [[ 1.000000,  0.000000,  0.000000], [ 0.000000,  1.000000,  0.000000], [ 0.000000,  0.000000,  1.000000]],
        [[ 0.866435,  0.177704, -0.044139], [ 0.049567,  0.939063,  0.011370], [-0.003453,  0.007233,  0.996220]],
        [[ 0.760729,  0.319078, -0.079807], [ 0.090568,  0.889315,  0.020117], [-0.006027,  0.013325,  0.992702]],
        [[ 0.675425,  0.433850, -0.109275], [ 0.125303,  0.847755,  0.026942], [-0.007950,  0.018572,  0.989378]],
        [[ 0.605511,  0.528560, -0.134071], [ 0.155318,  0.812366,  0.032316], [-0.009376,  0.023176,  0.986200]],
        [[ 0.547494,  0.607765, -0.155259], [ 0.181692,  0.781742,  0.036566], [-0.010410,  0.027275,  0.983136]],
        [[ 0.498864,  0.674741, -0.173604], [ 0.205199,  0.754872,  0.039929], [-0.011131,  0.030969,  0.980162]],
        [[ 0.457771,  0.731899, -0.189670], [ 0.226409,  0.731012,  0.042579], [-0.011595,  0.034333,  0.977261]],
        [[ 0.422823,  0.781057, -0.203881], [ 0.245752,  0.709602,  0.044646], [-0.011843,  0.037423,  0.974421]],
        [[ 0.392952,  0.823610, -0.216562], [ 0.263559,  0.690210,  0.046232], [-0.011910,  0.040281,  0.971630]],
        [[ 0.367322,  0.860646, -0.227968], [ 0.280085,  0.672501,  0.047413], [-0.011820,  0.042940,  0.968881]],
    ],
    // Tritanomaly, severity 0.0, 0.1, ..., 1.0
    [
        [[ 1.000000,  0.000000,  0.000000], [ 0.000000,  1.000000,  0.000000], [ 0.000000,  0.000000,  1.000000]],
        [[ 0.926670,  0.092514, -0.019184], [ 0.021191,  0.964503,  0.014306], [ 0.008437,  0.054813,  0.936750]],
        [[ 0.895720,  0.133330, -0.029050], [ 0.029997,  0.945400,  0.024603], [ 0.013027,  0.104707,  0.882266]],
        [[ 0.905871,  0.127791, -0.033662], [ 0.026856,  0.941251,  0.031893], [ 0.013410,  0.148296,  0.838294]],
        [[ 0.948035,  0.089490, -0.037526], [ 0.014364,  0.946792,  0.038844], [ 0.010853,  0.193991,  0.795156]],
        [[ 1.017277,  0.027029, -0.044306], [-0.006113,  0.958479,  0.047634], [ 0.006379,  0.248708,  0.744913]],
        [[ 1.104996, -0.046633, -0.058363], [-0.032137,  0.971635,  0.060503], [ 0.001336,  0.317922,  0.680742]],
        [[ 1.193214, -0.109812, -0.083402], [-0.058496,  0.979410,  0.079086], [-0.002346,  0.403492,  0.598854]],
        [[ 1.257728, -0.139648, -0.118081], [-0.078003,  0.975409,  0.102594], [-0.003316,  0.501214,  0.502102]],
        [[ 1.278864, -0.125333, -0.153531], [-0.084748,  0.957674,  0.127074], [-0.000989,  0.601151,  0.399838]],
        [[ 1.255528, -0.076749, -0.178779], [-0.078411,  0.930809,  0.147602], [ 0.004733,  0.691367,  0.303900]],
    ],
];
