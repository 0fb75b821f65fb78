//! Reading the numeric tables shipped in `assets/data/` (embedded with `include_str!`).

/// Parses comma-separated rows of `N` numbers, skipping `#` comments, blank lines and a
/// header line (the first non-comment line whose first field is not a number).
pub fn parse_rows<const N: usize>(text: &str) -> Result<Vec<[f64; N]>, String> {
    let mut rows = Vec::new();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')).peekable();
    if let Some(first) = lines.peek() {
        if first.split(',').next().map(|f| f.trim().parse::<f64>().is_err()) == Some(true) {
            lines.next();
        }
    }
    for line in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != N {
            return Err(format!("expected {N} fields in '{line}'"));
        }
        let mut row = [0.0; N];
        for (slot, field) in row.iter_mut().zip(&fields) {
            *slot = field.parse().map_err(|_| format!("'{field}' is not a number in '{line}'"))?;
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Parses a shipped table whose rows are `wavelength_nm, v1, ..., v(N-1)` at a constant
/// step, and returns (first wavelength, step, values). The tables are part of the build and
/// are checked by the tests, so a malformed one is a packaging bug: it panics with the reason.
pub fn parse_uniform_table<const N: usize>(name: &str, text: &str) -> (f64, f64, Vec<[f64; N]>) {
    let rows = parse_rows::<N>(text).unwrap_or_else(|e| panic!("shipped table {name}: {e}"));
    assert!(rows.len() >= 2, "shipped table {name} has fewer than two rows");
    let (first, step) = (rows[0][0], rows[1][0] - rows[0][0]);
    for (i, r) in rows.iter().enumerate() {
        assert!(
            (r[0] - (first + step * i as f64)).abs() < 1e-9,
            "shipped table {name}: wavelengths are not evenly spaced at row {i}"
        );
    }
    (first, step, rows)
}
