//! Sphere centres from a CSV file (a measured packing such as Finney's).
//!
//! Format: a header line naming the columns, then one sphere per line; the columns `X`, `Y`,
//! `Z` (any case) are the centre, any others (an `ID`) are ignored. Comma, semicolon, tab or
//! spaces separate fields; blank lines and lines starting with `#` are skipped; a UTF-8 byte
//! order mark is dropped. Units are the file's own (the generator's radius and voxel edge are
//! given in them).

use std::path::Path;

/// Reads the centres `[x, y, z]` at `path`; errors name the file and the line.
pub fn read_centres(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    let split = |line: &str| -> Vec<String> {
        line.split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .map(str::to_string)
            .collect()
    };
    let mut lines = text
        .trim_start_matches('\u{feff}')
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| format!("{name}: no header line (expected columns X, Y, Z)"))?;
    let columns = split(header);
    let col = |want: &str| {
        columns
            .iter()
            .position(|c| c.eq_ignore_ascii_case(want))
            .ok_or_else(|| format!("{name}: the header '{header}' has no column {want} (expected X, Y, Z)"))
    };
    let at = [col("X")?, col("Y")?, col("Z")?];
    let mut centres = Vec::new();
    for (n, line) in lines {
        let fields = split(line);
        let mut c = [0.0; 3];
        for (k, &j) in at.iter().enumerate() {
            c[k] = fields
                .get(j)
                .and_then(|f| f.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{name}: line {n}: no finite number in column {} of '{line}'", j + 1))?;
        }
        centres.push(c);
    }
    if centres.is_empty() {
        return Err(format!("{name}: no sphere centres after the header"));
    }
    Ok(centres)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::temp_text_file as write;

    #[test]
    fn reads_columns_by_name_with_a_byte_order_mark() {
        let f = write("\u{feff}ID,X,Y,Z\n1,0.5,-1,2\n# comment\n\n2, 3 ,4,5e-1\n");
        assert_eq!(read_centres(f.path()).unwrap(), vec![[0.5, -1.0, 2.0], [3.0, 4.0, 0.5]]);
        let f = write("z y x\n1 2 3\n");
        assert_eq!(read_centres(f.path()).unwrap(), vec![[3.0, 2.0, 1.0]]);
    }

    #[test]
    fn errors_name_file_and_line() {
        let f = write("ID,X,Y\n1,2,3\n");
        let e = read_centres(f.path()).unwrap_err();
        assert!(e.contains("no column Z") && e.contains(&f.path().display().to_string()), "{e}");
        let e = read_centres(write("X,Y,Z\n1,2,3\n1,nan,3\n").path()).unwrap_err();
        assert!(e.contains("line 3"), "{e}");
        assert!(read_centres(write("X,Y,Z\n").path()).unwrap_err().contains("no sphere centres"));
    }
}
