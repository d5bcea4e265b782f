//! VTK XML writers for ParaView: PolyData (`.vtp`: points, optional line cells, point and cell
//! data arrays) and ImageData (`.vti`: a voxel grid with one value per voxel). Binary payload
//! in one raw appended block (little-endian, 64-bit sizes), which ParaView reads directly; no
//! compression.
//!
//! Pore networks export pores as points and throats as lines; SPH exports particles as points
//! (one vertex cell each, so ParaView draws them without a glyph filter); flow fields on the
//! voxels export as ImageData cells.

use std::io::{self, Write};
use std::path::Path;

/// A named data array attached to points or cells. `components` is 1 (scalar), 3 (vector) or
/// 9 (tensor, row-major); invariant: `values.len() == components * n` for n points or cells.
#[derive(Clone, Debug)]
pub struct DataArray {
    /// Array name shown in ParaView (include the unit, e.g. `radius_m`).
    pub name: String,
    /// 1 for scalars, 3 for vectors, 9 for tensors.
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
    /// Tensor array from 3 × 3 tensors, row-major (ParaView shows a 9-component array as a
    /// tensor).
    pub fn tensor(name: impl Into<String>, values: &[[f64; 9]]) -> Self {
        DataArray { name: name.into(), components: 9, values: values.iter().flatten().copied().collect() }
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
        write_file(path, |w| self.write_to(w))
    }

    /// Writes the document to any writer (used by `write` and by tests).
    pub fn write_to(&self, w: &mut impl Write) -> io::Result<()> {
        let n = self.points.len();
        let (verts, lines) = if self.lines.is_empty() { (n, 0) } else { (0, self.lines.len()) };
        let mut blocks = Appended::default();
        let mut header = String::new();
        let i64_bytes = |v: &mut dyn Iterator<Item = i64>| v.flat_map(i64::to_le_bytes).collect::<Vec<u8>>();

        header.push_str(&format!(
            "  <PolyData>\n    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        ));
        header.push_str("      <PointData>\n");
        for a in &self.point_data {
            header.push_str(&blocks.array(a));
        }
        header.push_str("      </PointData>\n      <CellData>\n");
        if lines > 0 {
            for a in &self.cell_data {
                header.push_str(&blocks.array(a));
            }
        }
        header.push_str("      </CellData>\n      <Points>\n");
        header.push_str(&blocks.array(&DataArray::vector("Points", &self.points)));
        header.push_str("      </Points>\n");
        let (conn, offs): (Vec<i64>, Vec<i64>) = if lines > 0 {
            (self.lines.iter().flatten().map(|&i| i as i64).collect(), (1..=lines as i64).map(|k| 2 * k).collect())
        } else {
            ((0..n as i64).collect(), (1..=n as i64).collect())
        };
        let section = if lines > 0 { "Lines" } else { "Verts" };
        header.push_str(&format!("      <{section}>\n"));
        let at = blocks.push(i64_bytes(&mut conn.into_iter()));
        header.push_str(&array_tag("connectivity", "Int64", 1, at));
        let at = blocks.push(i64_bytes(&mut offs.into_iter()));
        header.push_str(&array_tag("offsets", "Int64", 1, at));
        header.push_str(&format!("      </{section}>\n    </Piece>\n  </PolyData>\n"));
        blocks.write_document(w, "PolyData", &header)
    }
}

/// A voxel grid with one tuple per voxel (VTK cells), for flow fields.
#[derive(Clone, Debug)]
pub struct ImageData {
    /// Voxels `[nx, ny, nz]`.
    pub cells: [usize; 3],
    /// Voxel edge (m); the grid's corner sits at the origin.
    pub spacing_m: f64,
    /// Arrays with one tuple per voxel, x fastest (the order of `.raw` files).
    pub cell_data: Vec<DataArray>,
}

impl ImageData {
    /// Writes the `.vti` file at `path`.
    pub fn write(&self, path: &Path) -> Result<(), VtkError> {
        let n: usize = self.cells.iter().product();
        for a in &self.cell_data {
            if a.values.len() != a.components * n {
                return Err(VtkError::ArrayLength {
                    name: a.name.clone(),
                    got: a.values.len(),
                    expected: a.components * n,
                });
            }
        }
        write_file(path, |w| self.write_to(w))
    }

    /// Writes the document to any writer.
    pub fn write_to(&self, w: &mut impl Write) -> io::Result<()> {
        let [nx, ny, nz] = self.cells;
        let h = self.spacing_m;
        let mut blocks = Appended::default();
        let extent = format!("0 {nx} 0 {ny} 0 {nz}");
        let mut header = format!(
            "  <ImageData WholeExtent=\"{extent}\" Origin=\"0 0 0\" Spacing=\"{h:e} {h:e} {h:e}\">\n    <Piece Extent=\"{extent}\">\n      <CellData>\n"
        );
        for a in &self.cell_data {
            header.push_str(&blocks.array(a));
        }
        header.push_str("      </CellData>\n    </Piece>\n  </ImageData>\n");
        blocks.write_document(w, "ImageData", &header)
    }
}

/// The appended binary section: blocks with their offsets, written after the XML header.
#[derive(Default)]
struct Appended {
    blocks: Vec<Vec<u8>>,
    offset: usize,
}

impl Appended {
    /// Adds a block; returns its offset in the appended section.
    fn push(&mut self, bytes: Vec<u8>) -> usize {
        let at = self.offset;
        self.offset += 8 + bytes.len();
        self.blocks.push(bytes);
        at
    }

    /// Adds a Float64 data array and returns its XML tag.
    fn array(&mut self, a: &DataArray) -> String {
        let at = self.push(a.values.iter().flat_map(|v| v.to_le_bytes()).collect());
        array_tag(&a.name, "Float64", a.components, at)
    }

    fn write_document(&self, w: &mut impl Write, kind: &str, header: &str) -> io::Result<()> {
        w.write_all(format!("<?xml version=\"1.0\"?>\n<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n").as_bytes())?;
        w.write_all(header.as_bytes())?;
        w.write_all(b"  <AppendedData encoding=\"raw\">\n   _")?;
        for b in &self.blocks {
            w.write_all(&(b.len() as u64).to_le_bytes())?;
            w.write_all(b)?;
        }
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    }
}

/// Creates `path` and writes a document into it through a buffer.
fn write_file(
    path: &Path,
    write: impl FnOnce(&mut io::BufWriter<std::fs::File>) -> io::Result<()>,
) -> Result<(), VtkError> {
    let io_err = |error| VtkError::Io { path: path.display().to_string(), error };
    let file = std::fs::File::create(path).map_err(io_err)?;
    let mut w = io::BufWriter::new(file);
    write(&mut w).map_err(io_err)?;
    w.flush().map_err(io_err)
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

    #[test]
    fn image_data_has_one_tuple_per_voxel_and_refuses_short_arrays() {
        let img = ImageData {
            cells: [3, 2, 1],
            spacing_m: 2e-6,
            cell_data: vec![DataArray::scalar("p_pa", vec![1.0; 6]), DataArray::vector("u", &[[0.0; 3]; 6])],
        };
        let mut out = Vec::new();
        img.write_to(&mut out).unwrap();
        let text = String::from_utf8_lossy(&out);
        assert!(
            text.contains("<ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"0 0 0\" Spacing=\"2e-6 2e-6 2e-6\">"),
            "{text}"
        );
        // Scalar block: 8 + 48 bytes, so the vector starts at 56.
        assert!(text.contains("Name=\"u\" NumberOfComponents=\"3\" format=\"appended\" offset=\"56\""));
        let short =
            ImageData { cells: [3, 2, 1], spacing_m: 1.0, cell_data: vec![DataArray::scalar("p", vec![1.0; 5])] };
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            short.write(&dir.path().join("x.vti")),
            Err(VtkError::ArrayLength { expected: 6, got: 5, .. })
        ));
    }
}
