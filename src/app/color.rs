//! `ashlar color`: the colour library from the command line, text by default, `--json`
//! (one JSON object on one line) for programs. Bad input is an `anyhow` error with a
//! one-line message; nothing here panics on user input.

use std::fmt;

use anyhow::{anyhow, bail, Context};
use serde::Serialize;

use crate::colour::blackbody::{blackbody_xy, blackbody_xyz, light_rgb_from_temperature};
use crate::colour::cct::{cct, mccamy_cct, Cct, MAX_MEANINGFUL_DUV};
use crate::colour::chromaticity::{check_xy, xy_to_uv_prime};
use crate::colour::cvd::Cvd;
use crate::colour::delta_e::{ciede2000, delta_e_76};
use crate::colour::gamut::linear_rgb_in_gamut;
use crate::colour::illuminant::{A_XY, D65_XY};
use crate::colour::rgb_space::xyz_to_linear_srgb;
use crate::colour::space::{convert, Space};
use crate::colour::transfer::{srgb_decode_rgb, srgb_encode_rgb};

/// Colour science: conversions, black bodies, colour temperature, colour differences and
/// colour-vision deficiency.
#[derive(clap::Args, Debug)]
pub struct ColorArgs {
    #[command(subcommand)]
    pub command: ColorCommand,
    /// Print one JSON object instead of text.
    #[arg(long, global = true)]
    pub json: bool,
}

/// The subcommands. Numbers are taken as text and parsed here, so that a wrong count or a
/// bad number is this command's one-line error, and negative numbers are allowed.
#[derive(clap::Subcommand, Debug)]
pub enum ColorCommand {
    /// Convert a colour: SPACE is srgb (encoded 0..1), linear-srgb, xyz, xyy, lab, luv,
    /// lch-ab, lch-uv, hsv or hls.
    Convert {
        /// Space of the given values.
        #[arg(long, value_name = "SPACE")]
        from: String,
        /// Space to convert to.
        #[arg(long, value_name = "SPACE")]
        to: String,
        /// Reference white for lab/luv/lch: d65, a, or x,y.
        #[arg(long, default_value = "d65", value_name = "WHITE")]
        white: String,
        /// The three components V1 V2 V3.
        #[arg(value_name = "V", allow_negative_numbers = true)]
        values: Vec<String>,
    },
    /// A black body's chromaticity and sRGB colour.
    Blackbody {
        /// Temperature in kelvin, 1000..100000.
        #[arg(value_name = "KELVIN", allow_negative_numbers = true)]
        values: Vec<String>,
    },
    /// Correlated colour temperature of a chromaticity, by both methods.
    Cct {
        /// Chromaticity x y.
        #[arg(value_name = "X_Y", allow_negative_numbers = true)]
        values: Vec<String>,
    },
    /// Colour difference of two CIELAB colours.
    DeltaE {
        /// L1 a1 b1 L2 a2 b2.
        #[arg(value_name = "LAB", allow_negative_numbers = true)]
        values: Vec<String>,
        /// 76 (Euclidean ΔE*ab) or 2000 (CIEDE2000).
        #[arg(long, default_value = "2000")]
        formula: String,
    },
    /// Simulate a colour-vision deficiency on an encoded sRGB colour.
    Cvd {
        /// protanopia, deuteranopia, tritanopia, or protanomaly/deuteranomaly/tritanomaly
        /// with an optional :SEVERITY in 0..1.
        kind: String,
        /// R G B, encoded sRGB 0..1.
        #[arg(value_name = "RGB", allow_negative_numbers = true)]
        values: Vec<String>,
    },
}

/// The result of one subcommand, printable as text or serialisable as JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Report {
    Convert(ConvertReport),
    Blackbody(BlackbodyReport),
    Cct(CctReport),
    DeltaE(DeltaEReport),
    Cvd(CvdReport),
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvertReport {
    pub from: &'static str,
    pub to: &'static str,
    pub white_xy: [f64; 2],
    pub input: [f64; 3],
    pub output: [f64; 3],
    pub xyz: [f64; 3],
    pub in_srgb_gamut: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlackbodyReport {
    pub kelvin: f64,
    pub xy: [f64; 2],
    pub uv_prime: [f64; 2],
    /// The chromaticity in linear sRGB at Y = 1, unclipped (negative when out of gamut).
    pub linear_srgb: [f64; 3],
    pub in_srgb_gamut: bool,
    /// What the renderer uses: negatives clipped, renormalised to Y = 1.
    pub light_rgb: [f64; 3],
    /// `light_rgb` scaled so its largest component is 1, then sRGB-encoded (a swatch).
    pub srgb_encoded: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CctReport {
    pub xy: [f64; 2],
    /// Search on the Planckian locus (accurate).
    pub accurate: Cct,
    /// McCamy's cubic.
    pub mccamy_kelvin: f64,
    /// McCamy minus accurate, K.
    pub difference_kelvin: f64,
    /// Whether |Duv| is within the 0.05 inside which CIE 015 considers a CCT meaningful.
    pub meaningful: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeltaEReport {
    pub formula: &'static str,
    pub lab1: [f64; 3],
    pub lab2: [f64; 3],
    pub delta_e: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CvdReport {
    pub cvd: Cvd,
    pub input_srgb: [f64; 3],
    /// The simulated colour, encoded sRGB clipped to 0..1.
    pub output_srgb: [f64; 3],
    /// The simulated colour in linear sRGB, unclipped.
    pub output_linear: [f64; 3],
}

/// Runs `ashlar color` and prints its report to stdout.
pub fn run(args: &ColorArgs) -> anyhow::Result<()> {
    let report = evaluate(&args.command)?;
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{report}");
    }
    Ok(())
}

/// Computes a subcommand's report without printing it.
pub fn evaluate(command: &ColorCommand) -> anyhow::Result<Report> {
    Ok(match command {
        ColorCommand::Convert { from, to, white, values } => {
            let (from, to): (Space, Space) = (from.parse()?, to.parse()?);
            let white_xy = parse_white(white)?;
            let [a, b, c] = parse_numbers::<3>(values, "V1 V2 V3")?;
            let (output, xyz) = convert(from, to, [a, b, c], white_xy)?;
            Report::Convert(ConvertReport {
                from: from.name(),
                to: to.name(),
                white_xy,
                input: [a, b, c],
                output,
                xyz,
                in_srgb_gamut: linear_rgb_in_gamut(xyz_to_linear_srgb(xyz)),
            })
        }
        ColorCommand::Blackbody { values } => {
            let [kelvin] = parse_numbers::<1>(values, "KELVIN")?;
            let xy = blackbody_xy(kelvin)?;
            let linear_srgb = xyz_to_linear_srgb(blackbody_xyz(kelvin)?);
            let light_rgb = light_rgb_from_temperature(kelvin)?;
            let max = light_rgb.iter().fold(0.0f64, |m, c| m.max(*c));
            Report::Blackbody(BlackbodyReport {
                kelvin,
                xy,
                uv_prime: xy_to_uv_prime(xy),
                linear_srgb,
                in_srgb_gamut: linear_srgb.iter().all(|c| *c >= 0.0),
                light_rgb,
                srgb_encoded: srgb_encode_rgb(light_rgb.map(|c| c / max)),
            })
        }
        ColorCommand::Cct { values } => {
            let [x, y] = parse_numbers::<2>(values, "X Y")?;
            let xy = check_xy([x, y])?;
            let accurate = cct(xy)?;
            let mccamy_kelvin = mccamy_cct(xy)?;
            Report::Cct(CctReport {
                xy,
                accurate,
                mccamy_kelvin,
                difference_kelvin: mccamy_kelvin - accurate.kelvin,
                meaningful: accurate.duv.abs() <= MAX_MEANINGFUL_DUV,
            })
        }
        ColorCommand::DeltaE { values, formula } => {
            let [l1, a1, b1, l2, a2, b2] = parse_numbers::<6>(values, "L1 A1 B1 L2 A2 B2")?;
            let (lab1, lab2) = (Space::Lab.check([l1, a1, b1])?, Space::Lab.check([l2, a2, b2])?);
            let (formula, delta_e) = match formula.trim() {
                "76" => ("76", delta_e_76(lab1, lab2)),
                "2000" => ("2000", ciede2000(lab1, lab2)),
                other => bail!("unknown delta-e formula '{other}': expected 76 or 2000"),
            };
            Report::DeltaE(DeltaEReport { formula, lab1, lab2, delta_e })
        }
        ColorCommand::Cvd { kind, values } => {
            let cvd: Cvd = kind.parse()?;
            let [r, g, b] = parse_numbers::<3>(values, "R G B")?;
            let input_srgb = Space::Srgb.check([r, g, b])?;
            let output_linear = cvd.simulate_linear(srgb_decode_rgb(input_srgb));
            Report::Cvd(CvdReport {
                cvd,
                input_srgb,
                output_srgb: srgb_encode_rgb(output_linear.map(|c| c.clamp(0.0, 1.0))),
                output_linear,
            })
        }
    })
}

/// Exactly `N` finite numbers from the positional arguments, named `names` in errors.
pub fn parse_numbers<const N: usize>(values: &[String], names: &str) -> anyhow::Result<[f64; N]> {
    if values.len() != N {
        bail!("expected {N} value{} ({names}), got {}", if N == 1 { "" } else { "s" }, values.len());
    }
    let mut out = [0.0; N];
    for (slot, text) in out.iter_mut().zip(values) {
        let v: f64 = text
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| anyhow!("'{text}' is not a finite number"))?;
        *slot = v;
    }
    Ok(out)
}

/// `d65`, `a`, or `x,y`.
pub fn parse_white(text: &str) -> anyhow::Result<[f64; 2]> {
    match text.trim().to_ascii_lowercase().as_str() {
        "d65" => Ok(D65_XY),
        "a" => Ok(A_XY),
        other => {
            let parts: Vec<String> = other.split(',').map(str::to_string).collect();
            let [x, y] = parse_numbers::<2>(&parts, "x,y")
                .with_context(|| format!("bad --white '{text}': expected d65, a or x,y"))?;
            Ok(check_xy([x, y])?)
        }
    }
}

fn triple(v: &[f64]) -> String {
    v.iter().map(|c| format!("{c:.6}")).collect::<Vec<_>>().join(" ")
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Report::Convert(r) => {
                writeln!(f, "{}: {}", r.to, triple(&r.output))?;
                if !r.in_srgb_gamut {
                    writeln!(f, "(outside the sRGB gamut)")?;
                }
                Ok(())
            }
            Report::Blackbody(r) => {
                writeln!(f, "temperature:   {} K", r.kelvin)?;
                writeln!(f, "xy:            {}", triple(&r.xy))?;
                writeln!(f, "u'v':          {}", triple(&r.uv_prime))?;
                writeln!(f, "linear sRGB:   {} (Y = 1)", triple(&r.linear_srgb))?;
                writeln!(f, "in sRGB gamut: {}", if r.in_srgb_gamut { "yes" } else { "no" })?;
                writeln!(f, "light RGB:     {} (clipped, Y = 1)", triple(&r.light_rgb))?;
                writeln!(f, "sRGB encoded:  {} (max = 1)", triple(&r.srgb_encoded))
            }
            Report::Cct(r) => {
                writeln!(f, "accurate: {:.2} K (Duv {:+.5})", r.accurate.kelvin, r.accurate.duv)?;
                writeln!(f, "McCamy:   {:.2} K", r.mccamy_kelvin)?;
                writeln!(f, "McCamy - accurate: {:+.2} K", r.difference_kelvin)?;
                if !r.meaningful {
                    writeln!(f, "(|Duv| > 0.05: CIE 015 considers a CCT meaningless here)")?;
                }
                Ok(())
            }
            Report::DeltaE(r) => writeln!(f, "delta E {}: {:.4}", r.formula, r.delta_e),
            Report::Cvd(r) => {
                let kind = r.cvd.kind.name();
                if r.cvd.kind.is_dichromacy() {
                    writeln!(f, "{kind}: {}", triple(&r.output_srgb))
                } else {
                    writeln!(f, "{kind}:{}: {}", r.cvd.severity, triple(&r.output_srgb))
                }
            }
        }
    }
}
