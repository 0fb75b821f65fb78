//! CIE 1931 2° standard observer colour-matching functions x̄(λ), ȳ(λ), z̄(λ).
//!
//! The 1 nm table from 360 to 830 nm (CIE 015:2004, as published by CVRL) ships as
//! `assets/data/ciexyz31_1nm.csv`, dumped from colour-science 0.4.7 (PyPI, BSD-3-Clause,
//! © 2013 Colour Developers), `colour.MSDS_CMFS['CIE 1931 2 Degree Standard Observer']`.

use std::sync::OnceLock;

use super::data::parse_uniform_table;

/// First wavelength of the table, nm.
pub const CMF_FIRST_NM: f64 = 360.0;
/// Last wavelength of the table, nm.
pub const CMF_LAST_NM: f64 = 830.0;
/// Spacing of the table, nm.
pub const CMF_STEP_NM: f64 = 1.0;

const CSV: &str = include_str!("../../assets/data/ciexyz31_1nm.csv");

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CmfSample {
    pub wavelength_nm: f64,
    /// (x̄, ȳ, z̄) at that wavelength.
    pub xyz: [f64; 3],
}

/// The whole table, 471 rows at 1 nm from 360 nm to 830 nm, parsed once.
pub fn cie1931_2deg() -> &'static [CmfSample] {
    static TABLE: OnceLock<Vec<CmfSample>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let (first, step, rows) = parse_uniform_table::<4>("ciexyz31_1nm.csv", CSV);
        assert!(first == CMF_FIRST_NM && step == CMF_STEP_NM, "CMF table grid changed");
        rows.iter().map(|r| CmfSample { wavelength_nm: r[0], xyz: [r[1], r[2], r[3]] }).collect()
    })
}

/// (x̄, ȳ, z̄) at any wavelength: linear interpolation inside 360–830 nm, zero outside
/// (the CIE tables end where the functions are below 1e-6 of their peak).
pub fn cmf_at(wavelength_nm: f64) -> [f64; 3] {
    let table = cie1931_2deg();
    if !(CMF_FIRST_NM..=CMF_LAST_NM).contains(&wavelength_nm) {
        return [0.0; 3];
    }
    let pos = (wavelength_nm - CMF_FIRST_NM) / CMF_STEP_NM;
    let i = (pos.floor() as usize).min(table.len() - 2);
    let t = pos - i as f64;
    let (a, b) = (table[i].xyz, table[i + 1].xyz);
    [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]))
}
