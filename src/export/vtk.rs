//! VTK XML PolyData (`.vtp`) writer for ParaView: points, optional line cells, point and cell
//! data arrays. Binary payload in one raw appended block (little-endian, 64-bit sizes), which
//! ParaView reads directly; no compression.
//!
//! Pore networks export pores as points and throats as lines; SPH exports particles as points
//! (one vertex cell each, so ParaView draws them without a glyph filter).

use std::io::{self, Write};
use std::path::Path;

/// A named data array attached to points or cells. `components` is 1 (scalar) or 3 (vector);
/// invariant: `values.len() == components * n` for n points or cells.
#[derive(Clone, Debug)]
pub struct DataArray {
    /// Array name shown in ParaView (include the unit, e.g. `radius_m`).
    pub name: String,
    /// 1 for scalars, 3 for vectors.
    pub components: usize,
    /// Values, component-interleaved.
    pub values: Vec<f64>,
}

impl DataArray {
    /// Scalar array.
    pub fn scalar(name: impl Into<String>, values: Vec<f64>) -> Self {
        DataArray { name: name.into(), components: 1, values }
    }
    /// Vector array from 3-vectors.
    pub fn vector(name: impl Into<String>, values: &[[f64; 3]]) -> Self {
        DataArray { name: name.into(), components: 3, values: values.iter().flatten().copied().collect() }
    }
}

/// Points with optional line cells. Without lines every point becomes a vertex cell.
#[derive(Clone, Debug, Default)]
pub struct PolyData {
    /// Point coordinates in metres (or the caller's stated unit).
    pub points: Vec<[f64; 3]>,
    /// Line cells as pairs of point indices.
    pub lines: Vec<[u32; 2]>,
    /// Arrays with one tuple per point.
    pub point_data: Vec<DataArray>,
    /// Arrays with one tuple per line (ignored when there are no lines).
    pub cell_data: Vec<DataArray>,
}

/// Why a PolyData could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// An array's length does not match the number of points or cells it belongs to.
    #[error("VTK array '{name}' has {got} values, expected {expected}")]
    ArrayLength {
        /// Array name.
        name: String,
        /// Values present.
        got: usize,
        /// Values needed.
        expected: usize,
    },
    /// A line refers to a point that does not exist.
    #[error("VTK line refers to point {index} but there are only {points} points")]
    LineIndex {
        /// Offending index.
        index: u32,
        /// Number of points.
        points: usize,
    },
    /// Writing failed.
    #[error("{path}: {error}")]
    Io {
        /// File being written.
        path: String,
        /// Underlying error (part of the message, not a `source`, so `{:#}` does not print it twice).
        error: io::Error,
    },
}

impl PolyData {
    fn validate(&self) -> Result<(), VtkError> {
        let n = self.points.len();
        let check = |a: &DataArray, count: usize| {
            let expected = a.components * count;
            if a.values.len() != expected {
                return Err(VtkError::ArrayLength { name: a.name.clone(), got: a.values.len(), expected });
            }
            Ok(())
        };
        for a in &self.point_data {
            check(a, n)?;
        }
        if !self.lines.is_empty() {
            for a in &self.cell_data {
                check(a, self.lines.len())?;
            }
        }
        if let Some(&index) = self.lines.iter().flatten().find(|&&i| i as usize >= n) {
            return Err(VtkError::LineIndex { index, points: n });
        }
        Ok(())
    }

    /// Writes the `.vtp` file at `path`.
    pub fn write(&self, path: &Path) -> Result<(), VtkError> {
        self.validate()?;
        let io_err = |error| VtkError::Io { path: path.display().to_string(), error };
        let file = std::fs::File::create(path).map_err(io_err)?;
        let mut w = io::BufWriter::new(file);
        self.write_to(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)
    }

    /// Writes the document to any writer (used by `write` and by tests).
    pub fn write_to(&self, w: &mut impl Write) -> io::Result<()> {
        let n = self.points.len();
        let (verts, lines) = if self.lines.is_empty() { (n, 0) } else { (0, self.lines.len()) };
        let mut blocks: Vec<Vec<u8>> = Vec::new();
        let mut offset = 0usize;
        let mut header = String::new();
        let mut push_block = |bytes: Vec<u8>, blocks: &mut Vec<Vec<u8>>| {
            let at = offset;
            offset += 8 + bytes.len();
            blocks.push(bytes);
            at
        };
        let f64_bytes = |v: &mut dyn Iterator<Item = f64>| v.flat_map(f64::to_le_bytes).collect::<Vec<u8>>();
        let i64_bytes = |v: &mut dyn Iterator<Item = i64>| v.flat_map(i64::to_le_bytes).collect::<Vec<u8>>();

        header.push_str(&format!(
            "  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        ));
        header.push_str("      <PointData>\n");
        for a in &self.point_data {
            let at = push_block(f64_bytes(&mut a.values.iter().copied()), &mut blocks);
            header.push_str(&array_tag(&a.name, "Float64", a.components, at));
        }
        header.push_str("      </PointData>\n      <CellData>\n");
        if lines > 0 {
            for a in &self.cell_data {
                let at = push_block(f64_bytes(&mut a.values.iter().copied()), &mut blocks);
                header.push_str(&array_tag(&a.name, "Float64", a.components, at));
            }
        }
        header.push_str("      </CellData>\n      <Points>\n");
        let at = push_block(f64_bytes(&mut self.points.iter().flatten().copied()), &mut blocks);
        header.push_str(&array_tag("Points", "Float64", 3, at));
        header.push_str("      </Points>\n");
        let (conn, offs): (Vec<i64>, Vec<i64>) = if lines > 0 {
            (self.lines.iter().flatten().map(|&i| i as i64).collect(), (1..=lines as i64).map(|k| 2 * k).collect())
        } else {
            ((0..n as i64).collect(), (1..=n as i64).collect())
        };
        let section = if lines > 0 { "Lines" } else { "Verts" };
        header.push_str(&format!("      <{section}>\n"));
        let at = push_block(i64_bytes(&mut conn.into_iter()), &mut blocks);
        header.push_str(&array_tag("connectivity", "Int64", 1, at));
        let at = push_block(i64_bytes(&mut offs.into_iter()), &mut blocks);
        header.push_str(&array_tag("offsets", "Int64", 1, at));
        header.push_str(&format!("      </{section}>\n    </Piece>\n  </PolyData>\n"));

        w.write_all(b"<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n")?;
        w.write_all(header.as_bytes())?;
        w.write_all(b"  <AppendedData encoding=\"raw\">\n   _")?;
        for b in &blocks {
            w.write_all(&(b.len() as u64).to_le_bytes())?;
            w.write_all(b)?;
        }
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    }
}

fn array_tag(name: &str, ty: &str, components: usize, offset: usize) -> String {
    let name = name.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;");
    format!("        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"appended\" offset=\"{offset}\"/>\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(p: &PolyData) -> Vec<u8> {
        let mut out = Vec::new();
        p.write_to(&mut out).unwrap();
        out
    }

    #[test]
    fn vertices_when_no_lines_and_offsets_chain() {
        let p = PolyData {
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            point_data: vec![DataArray::scalar("radius_m", vec![0.5, 0.25])],
            ..Default::default()
        };
        let bytes = doc(&p);
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("NumberOfVerts=\"2\" NumberOfLines=\"0\""));
        // radius block: 8 + 16 bytes, so the points block starts at 24.
        assert!(text.contains("Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"24\""));
        // The appended block holds the radius values right after its size header.
        let start = bytes.windows(4).position(|w| w == b"   _").unwrap() + 4;
        assert_eq!(u64::from_le_bytes(bytes[start..start + 8].try_into().unwrap()), 16);
        assert_eq!(f64::from_le_bytes(bytes[start + 8..start + 16].try_into().unwrap()), 0.5);
    }

    #[test]
    fn lines_and_bad_arrays_are_checked() {
        let mut p = PolyData { points: vec![[0.0; 3], [1.0, 1.0, 1.0]], lines: vec![[0, 1]], ..Default::default() };
        assert!(String::from_utf8_lossy(&doc(&p)).contains("NumberOfLines=\"1\""));
        p.cell_data.push(DataArray::scalar("g", vec![1.0, 2.0]));
        assert!(matches!(p.validate(), Err(VtkError::ArrayLength { .. })));
        p.cell_data.clear();
        p.lines.push([0, 5]);
        assert!(matches!(p.validate(), Err(VtkError::LineIndex { index: 5, .. })));
    }
}
