//! Number formatting with units for the text reports.

/// A length in metres with a readable SI prefix and 4 significant digits: `2.250 µm`, `225.0 µm`.
pub fn length(m: f64) -> String {
    let (v, unit) = match m.abs() {
        a if a >= 1.0 || a == 0.0 => (m, "m"),
        a if a >= 1e-3 => (m * 1e3, "mm"),
        a if a >= 1e-6 => (m * 1e6, "µm"),
        _ => (m * 1e9, "nm"),
    };
    let decimals = (3 - v.abs().log10().floor().max(0.0) as i32).max(0) as usize;
    format!("{v:.decimals$} {unit}")
}

/// Writes `value` as pretty JSON to `path`, or to stdout for `-`.
pub fn write_json(path: &std::path::Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    use anyhow::Context;
    let text = serde_json::to_string_pretty(value).context("serialising the report")?;
    if path.as_os_str() == "-" {
        println!("{text}");
        Ok(())
    } else {
        std::fs::write(path, text + "\n").with_context(|| format!("{}: cannot write JSON report", path.display()))
    }
}
