//! The seed conduit model's α(ξ) table from a CSV file.
//!
//! Format: one `xi,alpha` pair per line (comma, semicolon, tab or spaces between), ξ strictly
//! increasing, α > 0; blank lines and lines starting with `#` are skipped, and a first line
//! that is not numeric is taken as a header. ξ is poresph's section shape parameter
//! θ^(1/3)/γ^(1/2) (see `poresph_network::extract::section_shape` for θ and γ).

use poresph_network::conductance::AlphaTable;
use std::path::Path;

/// Reads the table at `path`; errors name the file and the line.
pub fn read_alpha_table(path: &Path) -> Result<AlphaTable, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    let mut points = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> =
            line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let parsed: Option<Vec<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 => points.push((v[0], v[1])),
            None if first => {}
            _ => return Err(format!("{name}: line {}: expected two numbers 'xi,alpha', got '{line}'", i + 1)),
        }
        first = false;
    }
    AlphaTable::new(&points, name.clone()).map_err(|e| format!("{name}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::temp_text_file as write;

    #[test]
    fn reads_header_comments_and_separators() {
        let f = write("# calibration\nxi,alpha\n0.2, 0.05\n0.6;0.09\n\n1.0\t0.125\n");
        let t = read_alpha_table(f.path()).unwrap();
        assert!((t.alpha(0.4) - 0.07).abs() < 1e-15);
    }

    #[test]
    fn errors_name_file_and_line() {
        let f = write("xi,alpha\n0.2,0.05\n0.3,abc\n");
        let e = read_alpha_table(f.path()).unwrap_err();
        assert!(e.contains("line 3") && e.contains(&f.path().display().to_string()), "{e}");
        let f = write("0.5,0.1\n0.4,0.1\n");
        assert!(read_alpha_table(f.path()).unwrap_err().contains("does not increase"));
        assert!(read_alpha_table(Path::new("/nonexistent/alpha.csv")).unwrap_err().contains("/nonexistent/alpha.csv"));
    }
}
