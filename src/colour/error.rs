//! Errors of the colour library: every fallible function returns [`ColourError`].

/// What went wrong in a colour computation or while reading a colour argument.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ColourError {
    /// A black-body temperature outside the range the library supports.
    #[error("temperature {0} K is outside the supported range 1000..=100000 K")]
    TemperatureOutOfRange(f64),
    /// A chromaticity that does not describe a colour (y = 0 with Y > 0, negative, NaN...).
    #[error("chromaticity ({x}, {y}) is invalid: {reason}")]
    InvalidChromaticity { x: f64, y: f64, reason: &'static str },
    /// The correlated colour temperature search found no point of the Planckian locus
    /// between 1000 K and 100000 K nearest to the chromaticity.
    #[error("chromaticity ({x}, {y}) has no correlated colour temperature in 1000..=100000 K")]
    CctOutOfRange { x: f64, y: f64 },
    /// A colour-vision deficiency name that is not one of the six known kinds.
    #[error(
        "unknown colour-vision deficiency '{0}': expected protanopia, deuteranopia, tritanopia, \
         protanomaly, deuteranomaly or tritanomaly"
    )]
    UnknownCvd(String),
    /// A CVD severity that is not a number in 0..=1.
    #[error("severity '{0}' is not a number from 0 to 1")]
    InvalidSeverity(String),
    /// A dichromat given a severity (dichromacy is severity 1 by definition).
    #[error("'{0}' is a dichromacy and takes no severity; use the anomaly ('{1}:S') instead")]
    SeverityOnDichromat(String, String),
    /// Primaries whose chromaticities are collinear (or a white with y = 0).
    #[error("the primaries and white point do not define an RGB space (singular matrix)")]
    SingularMatrix,
    /// A colour space name that is not one of [`crate::colour::space::Space::ALL`].
    #[error(
        "unknown colour space '{0}': expected srgb, linear-srgb, xyz, xyy, lab, luv, lch-ab, \
         lch-uv, hsv or hls"
    )]
    UnknownSpace(String),
    /// A component outside the range its space allows.
    #[error("{space} value out of range: {reason}")]
    OutOfRange { space: &'static str, reason: String },
    /// A conversion whose result is not finite (e.g. L*u*v* with v′ = 0).
    #[error("the conversion from {from} to {to} is undefined for this colour")]
    Undefined { from: &'static str, to: &'static str },
    /// A sampled spectrum that cannot be integrated.
    #[error("invalid spectrum: {0}")]
    InvalidSpectrum(&'static str),
}
