//! The `ashlar color` command: conversions, the other sub-commands, and one-line errors.

mod common;

use ashlar::app::color::{evaluate, parse_numbers, parse_white, ColorArgs, Report};
use ashlar::colour::illuminant::{A_XY, D65_XY};
use ashlar::colour::space::{convert, Space};
use clap::Parser;
use common::cpu::{hue_diff, max_abs_diff};

// ---------------------------------------------------------------- CLI

#[derive(Parser)]
struct TestCli {
    #[command(flatten)]
    args: ColorArgs,
}

fn cli(argv: &[&str]) -> anyhow::Result<Report> {
    let parsed = TestCli::try_parse_from(std::iter::once("color").chain(argv.iter().copied()))?;
    evaluate(&parsed.args.command)
}

fn one_line_error(argv: &[&str]) -> String {
    let e = format!("{:#}", cli(argv).unwrap_err());
    assert!(!e.contains('\n'), "multi-line error: {e}");
    e
}

#[test]
fn cli_convert() {
    let Report::Convert(r) = cli(&["convert", "--from", "srgb", "--to", "lab", "1", "1", "1"]).unwrap() else {
        panic!("wrong report")
    };
    assert!(max_abs_diff(&r.output, &[100.0, 0.0, 0.0]) < 1e-9);
    // Negative values and the global --json flag after them.
    let parsed =
        TestCli::try_parse_from(["color", "convert", "--from", "lab", "--to", "srgb", "50", "-20", "-30", "--json"])
            .unwrap();
    assert!(parsed.args.json);
    let Report::Convert(r) = evaluate(&parsed.args.command).unwrap() else { panic!("wrong report") };
    assert!(!r.in_srgb_gamut);
    let json = serde_json::to_value(Report::Convert(r)).unwrap();
    assert_eq!(json["to"], "srgb");
    // Every pair of spaces converts a mid colour.
    for (from, _) in Space::ALL {
        let v = to_space(from, [0.4, 0.5, 0.3]);
        for (to, to_name) in Space::ALL {
            let (out, _) = convert(from, to, v, D65_XY).unwrap();
            let expected = to_space(to, [0.4, 0.5, 0.3]);
            let close = if matches!(to, Space::Hsv | Space::Hls | Space::LchAb | Space::LchUv) {
                (out[0] - expected[0]).abs() < 1e-6 || hue_diff(out[0], expected[0]) < 1e-6
            } else {
                true
            };
            assert!(close && max_abs_diff(&out[1..], &expected[1..]) < 1e-6, "{to_name}");
        }
    }
    // The white option.
    assert_eq!(parse_white("a").unwrap(), A_XY);
    assert_eq!(parse_white("0.3457,0.3585").unwrap(), [0.3457, 0.3585]);
}

fn to_space(space: Space, srgb: [f64; 3]) -> [f64; 3] {
    space.from_xyz(Space::Srgb.to_xyz(srgb, D65_XY).unwrap(), D65_XY).unwrap()
}

#[test]
fn cli_other_commands() {
    let Report::Blackbody(r) = cli(&["blackbody", "6500"]).unwrap() else { panic!() };
    assert!(r.in_srgb_gamut && max_abs_diff(&r.xy, &[0.3135, 0.3236]) < 1e-4);
    let Report::Cct(r) = cli(&["cct", "0.31271", "0.32902"]).unwrap() else { panic!() };
    assert!((r.accurate.kelvin - 6504.0).abs() < 1.0 && r.meaningful);
    assert!((r.difference_kelvin - (r.mccamy_kelvin - r.accurate.kelvin)).abs() < 1e-12);
    let Report::DeltaE(r) = cli(&["delta-e", "50", "2.6772", "-79.7751", "50", "0", "-82.7485"]).unwrap() else {
        panic!()
    };
    assert!((r.delta_e - 2.0425).abs() < 1e-4);
    let Report::DeltaE(r) = cli(&["delta-e", "50", "0", "0", "50", "3", "4", "--formula", "76"]).unwrap() else {
        panic!()
    };
    assert_eq!(r.delta_e, 5.0);
    let Report::Cvd(r) = cli(&["cvd", "protanomaly:0.6", "1", "1", "1"]).unwrap() else { panic!() };
    assert!(max_abs_diff(&r.output_srgb, &[1.0; 3]) < 1e-5);
}

#[test]
fn cli_errors_are_one_line() {
    let cases: [(&[&str], &str); 12] = [
        (&["convert", "--from", "rgb", "--to", "lab", "1", "1", "1"], "unknown colour space 'rgb'"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "1"], "expected 3 values"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "1", "1.5"], "outside 0..1"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "x", "1"], "'x' is not a finite number"),
        (&["convert", "--from", "xyz", "--to", "lab", "1", "-1", "1"], "negative"),
        (&["convert", "--from", "xyy", "--to", "lab", "0.8", "0.5", "1"], "x + y <= 1"),
        (&["convert", "--from", "lab", "--to", "srgb", "--white", "0.3,x", "50", "0", "0"], "--white"),
        (&["blackbody", "500"], "outside the supported range"),
        (&["blackbody", "inf"], "not a finite number"),
        (&["cct", "0.9", "0.05"], "chromaticity"),
        (&["delta-e", "50", "0", "0", "50", "0", "0", "--formula", "94"], "expected 76 or 2000"),
        (&["cvd", "redblind", "1", "1", "1"], "unknown colour-vision deficiency"),
    ];
    for (argv, needle) in cases {
        let e = one_line_error(argv);
        assert!(e.contains(needle), "{argv:?}: '{e}' lacks '{needle}'");
    }
    assert!(parse_numbers::<2>(&["1".into(), "nan".into()], "X Y").is_err());
}
