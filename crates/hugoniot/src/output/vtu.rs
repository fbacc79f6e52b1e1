//! VTK XML UnstructuredGrid particle snapshots (`snapshots/NNNNNN.vtu`).
//!
//! Encoding: **appended raw binary** (`<AppendedData encoding="raw">`), little-endian, with
//! `header_type="UInt64"`. Every array's block in the appended section is an 8-byte
//! unsigned byte count followed by the raw little-endian values; each `DataArray`'s
//! `offset` is the position of its block counted from the byte after the `_` that opens
//! the section. This is the layout VTK's own writer produces with
//! `SetDataModeToAppended(); EncodeAppendedDataOff()`, read by `vtkXMLUnstructuredGridReader`
//! and ParaView. It is chosen over inline base64 because it is about 25 % smaller, needs
//! no encoder, streams arrays of any size (64-bit headers), and has none of base64's
//! ambiguity about whether the length header is encoded apart from the data.
//!
//! The file holds one `Piece`: the points (`Float64`, 3 components, unused ones zero), one
//! `VTK_VERTEX` cell per point (`connectivity` 0..n and `offsets` 1..n as `Int64`, `types`
//! all 1 as `UInt8`), the point-data arrays given by the caller (`Float64` or `Int32`),
//! and the snapshot time as the `FieldData` array `TimeValue` (ASCII, shortest
//! round-trip decimal; ParaView uses it as the time of the dataset).

use super::atomic::AtomicWriter;
use super::with_path;
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::Path;

/// The values of one point-data array: `n * components` values, point-major
/// (`[x0, y0, z0, x1, ...]` for a 3-vector).
#[derive(Debug, Clone, Copy)]
pub enum VtuData<'a> {
    /// Written as `Float64`.
    F64(&'a [f64]),
    /// Written as `Int32` (e.g. the body index).
    I32(&'a [i32]),
}

impl VtuData<'_> {
    fn len(&self) -> usize {
        match self {
            VtuData::F64(d) => d.len(),
            VtuData::I32(d) => d.len(),
        }
    }

    fn type_name(&self) -> &'static str {
        match self {
            VtuData::F64(_) => "Float64",
            VtuData::I32(_) => "Int32",
        }
    }

    fn byte_len(&self) -> u64 {
        match self {
            VtuData::F64(d) => 8 * d.len() as u64,
            VtuData::I32(d) => 4 * d.len() as u64,
        }
    }
}

/// One point-data array of a snapshot: `name` as ParaView shows it, `components` values
/// per point (1 scalar, 3 vector, 6 or 9 tensor).
#[derive(Debug, Clone, Copy)]
pub struct VtuField<'a> {
    pub name: &'a str,
    pub components: usize,
    pub data: VtuData<'a>,
}

/// Escape `s` for use inside a double-quoted XML attribute.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// Write `values` as little-endian bytes through a small staging buffer.
fn write_le<W: Write, const N: usize>(
    w: &mut W,
    values: impl Iterator<Item = [u8; N]>,
) -> io::Result<()> {
    let mut buf = Vec::with_capacity(1 << 16);
    for v in values {
        buf.extend_from_slice(&v);
        if buf.len() >= (1 << 16) - N {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)
}

/// The XML a snapshot starts with: the file and grid tags and the time, up to the
/// `<Piece>` tag (both writers, the same bytes).
fn write_preamble(xml: &mut String, time: f64, points: usize, cells: usize) {
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        xml,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    );
    let _ = writeln!(xml, "  <UnstructuredGrid>");
    let _ = writeln!(xml, "    <FieldData>");
    let _ = writeln!(
        xml,
        "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time:?}</DataArray>"
    );
    let _ = writeln!(xml, "    </FieldData>");
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">"
    );
}

/// One field's `<DataArray>` tag at `offset` in the appended block.
fn write_field_tag(xml: &mut String, f: &VtuField, offset: u64) {
    let _ = writeln!(
        xml,
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>",
        f.data.type_name(),
        xml_escape(f.name),
        f.components
    );
}

/// Write a particle snapshot to `path` atomically (see the module documentation for the
/// format). `time` (s) goes into `FieldData/TimeValue`. Every field must hold
/// `points.len() * components` values, and `components >= 1`; otherwise nothing is
/// written and the error (`InvalidInput`) names the path and the field.
pub fn write_vtu(
    path: &Path,
    points: &[[f64; 3]],
    fields: &[VtuField],
    time: f64,
) -> io::Result<()> {
    let n = points.len();
    for f in fields {
        if f.components == 0 || f.data.len() != n * f.components {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: field `{}` has {} values, expected {} points x {} components",
                    path.display(),
                    f.name,
                    f.data.len(),
                    n,
                    f.components
                ),
            ));
        }
    }

    // Appended blocks in order: the fields, points, connectivity, offsets, types.
    let mut offset = 0u64;
    let mut next = |bytes: u64| {
        let o = offset;
        offset += 8 + bytes;
        o
    };
    let field_offsets: Vec<u64> = fields.iter().map(|f| next(f.data.byte_len())).collect();
    let n64 = n as u64;
    let points_offset = next(24 * n64);
    let conn_offset = next(8 * n64);
    let offs_offset = next(8 * n64);
    let types_offset = next(n64);

    let mut xml = String::new();
    write_preamble(&mut xml, time, n, n);
    let _ = writeln!(xml, "      <PointData>");
    for (f, o) in fields.iter().zip(&field_offsets) {
        write_field_tag(&mut xml, f, *o);
    }
    let _ = writeln!(xml, "      </PointData>");
    let _ = writeln!(xml, "      <Points>");
    let _ = writeln!(
        xml,
        "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{points_offset}\"/>"
    );
    let _ = writeln!(xml, "      </Points>");
    let _ = writeln!(xml, "      <Cells>");
    let _ = writeln!(
        xml,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{conn_offset}\"/>"
    );
    let _ = writeln!(
        xml,
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{offs_offset}\"/>"
    );
    let _ = writeln!(
        xml,
        "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"{types_offset}\"/>"
    );
    let _ = writeln!(xml, "      </Cells>");
    let _ = writeln!(xml, "    </Piece>");
    let _ = writeln!(xml, "  </UnstructuredGrid>");
    let _ = write!(xml, "  <AppendedData encoding=\"raw\">\n   _");

    let mut w = AtomicWriter::create(path)?;
    let body = |w: &mut AtomicWriter| -> io::Result<()> {
        w.write_all(xml.as_bytes())?;
        for f in fields {
            w.write_all(&f.data.byte_len().to_le_bytes())?;
            match f.data {
                VtuData::F64(d) => write_le(w, d.iter().map(|x| x.to_le_bytes()))?,
                VtuData::I32(d) => write_le(w, d.iter().map(|x| x.to_le_bytes()))?,
            }
        }
        w.write_all(&(24 * n64).to_le_bytes())?;
        write_le(
            w,
            points
                .iter()
                .flat_map(|p| p.iter())
                .map(|x| x.to_le_bytes()),
        )?;
        w.write_all(&(8 * n64).to_le_bytes())?;
        write_le(w, (0..n64 as i64).map(|i| i.to_le_bytes()))?;
        w.write_all(&(8 * n64).to_le_bytes())?;
        write_le(w, (1..=n64 as i64).map(|i| i.to_le_bytes()))?;
        w.write_all(&n64.to_le_bytes())?;
        write_le(w, std::iter::repeat_n([1u8], n))?;
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    };
    body(&mut w).map_err(|e| with_path(path, e))?;
    w.commit()
}

/// Write a hexahedral mesh snapshot to `path` atomically (a finite-element body): VTK
/// hexahedra (cell type 12) over `points`, with `point_fields` on the nodes and
/// `cell_fields` on the elements, in the particle snapshots' appended raw binary layout.
pub fn write_hex_vtu(
    path: &Path,
    points: &[[f64; 3]],
    cells: &[[u32; 8]],
    point_fields: &[VtuField],
    cell_fields: &[VtuField],
    time: f64,
) -> io::Result<()> {
    let (n, m) = (points.len(), cells.len());
    for (f, count, what) in point_fields
        .iter()
        .map(|f| (f, n, "points"))
        .chain(cell_fields.iter().map(|f| (f, m, "cells")))
    {
        if f.components == 0 || f.data.len() != count * f.components {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: field `{}` has {} values, expected {count} {what} x {} components",
                    path.display(),
                    f.name,
                    f.data.len(),
                    f.components
                ),
            ));
        }
    }
    let mut offset = 0u64;
    let mut next = |bytes: u64| {
        let o = offset;
        offset += 8 + bytes;
        o
    };
    let pf: Vec<u64> = point_fields
        .iter()
        .map(|f| next(f.data.byte_len()))
        .collect();
    let cf: Vec<u64> = cell_fields
        .iter()
        .map(|f| next(f.data.byte_len()))
        .collect();
    let (n64, m64) = (n as u64, m as u64);
    let points_offset = next(24 * n64);
    let conn_offset = next(64 * m64);
    let offs_offset = next(8 * m64);
    let types_offset = next(m64);
    let mut xml = String::new();
    write_preamble(&mut xml, time, n, m);
    for (tag, fields, offs) in [
        ("PointData", point_fields, &pf),
        ("CellData", cell_fields, &cf),
    ] {
        let _ = writeln!(xml, "      <{tag}>");
        for (f, o) in fields.iter().zip(offs.iter()) {
            write_field_tag(&mut xml, f, *o);
        }
        let _ = writeln!(xml, "      </{tag}>");
    }
    let _ = writeln!(xml, "      <Points>");
    let _ = writeln!(
        xml,
        "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{points_offset}\"/>"
    );
    let _ = writeln!(xml, "      </Points>");
    let _ = writeln!(xml, "      <Cells>");
    for (name, ty, o) in [
        ("connectivity", "Int64", conn_offset),
        ("offsets", "Int64", offs_offset),
        ("types", "UInt8", types_offset),
    ] {
        let _ = writeln!(
            xml,
            "        <DataArray type=\"{ty}\" Name=\"{name}\" format=\"appended\" offset=\"{o}\"/>"
        );
    }
    let _ = writeln!(xml, "      </Cells>");
    let _ = writeln!(xml, "    </Piece>");
    let _ = writeln!(xml, "  </UnstructuredGrid>");
    let _ = write!(xml, "  <AppendedData encoding=\"raw\">\n   _");
    let mut w = AtomicWriter::create(path)?;
    let body = |w: &mut AtomicWriter| -> io::Result<()> {
        w.write_all(xml.as_bytes())?;
        for f in point_fields.iter().chain(cell_fields) {
            w.write_all(&f.data.byte_len().to_le_bytes())?;
            match f.data {
                VtuData::F64(d) => write_le(w, d.iter().map(|x| x.to_le_bytes()))?,
                VtuData::I32(d) => write_le(w, d.iter().map(|x| x.to_le_bytes()))?,
            }
        }
        w.write_all(&(24 * n64).to_le_bytes())?;
        write_le(
            w,
            points
                .iter()
                .flat_map(|p| p.iter())
                .map(|x| x.to_le_bytes()),
        )?;
        w.write_all(&(64 * m64).to_le_bytes())?;
        write_le(w, cells.iter().flatten().map(|&c| (c as i64).to_le_bytes()))?;
        w.write_all(&(8 * m64).to_le_bytes())?;
        write_le(w, (1..=m64 as i64).map(|i| (8 * i).to_le_bytes()))?;
        w.write_all(&m64.to_le_bytes())?;
        write_le(w, std::iter::repeat_n([12u8], m))?;
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    };
    body(&mut w).map_err(|e| with_path(path, e))?;
    w.commit()
}

/// The attributes of every `<DataArray ...>` tag in `xml`, each with the byte position of
/// the tag.
fn data_array_tags(xml: &str) -> Vec<(usize, Vec<(String, String)>)> {
    let mut tags = Vec::new();
    let mut from = 0;
    while let Some(i) = xml[from..].find("<DataArray") {
        let start = from + i;
        let end = xml[start..].find('>').map_or(xml.len(), |j| start + j);
        tags.push((
            start,
            parse_attributes(&xml[start + "<DataArray".len()..end]),
        ));
        from = end;
    }
    tags
}

/// Parse `key="value"` pairs (the subset of XML attribute syntax `write_vtu` emits).
fn parse_attributes(s: &str) -> Vec<(String, String)> {
    let mut attrs = Vec::new();
    let mut rest = s;
    while let Some(eq) = rest.find("=\"") {
        let key = rest[..eq].trim().trim_start_matches('/').trim().to_string();
        let after = &rest[eq + 2..];
        let Some(close) = after.find('"') else { break };
        attrs.push((key, xml_unescape(&after[..close])));
        rest = &after[close + 1..];
    }
    attrs
}

fn attr<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

fn invalid(path: &Path, msg: impl std::fmt::Display) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("{}: {msg}", path.display()),
    )
}

/// Read the snapshot time (`FieldData/TimeValue`) of a file written by [`write_vtu`].
pub fn read_vtu_time(path: &Path) -> io::Result<f64> {
    let bytes = std::fs::read(path).map_err(|e| with_path(path, e))?;
    let (xml, _) = split_appended(path, &bytes)?;
    let key = "Name=\"TimeValue\"";
    let i = xml.find(key).ok_or_else(|| invalid(path, "no TimeValue"))?;
    let open = xml[i..]
        .find('>')
        .ok_or_else(|| invalid(path, "bad TimeValue"))?
        + i
        + 1;
    let close = xml[open..]
        .find('<')
        .ok_or_else(|| invalid(path, "bad TimeValue"))?
        + open;
    xml[open..close]
        .trim()
        .parse()
        .map_err(|e| invalid(path, format!("TimeValue: {e}")))
}

/// Split a file into its XML header (text before `<AppendedData`) and the appended bytes
/// (after the `_`).
fn split_appended<'a>(path: &Path, bytes: &'a [u8]) -> io::Result<(&'a str, &'a [u8])> {
    let tag = b"<AppendedData";
    let pos = bytes
        .windows(tag.len())
        .position(|w| w == tag)
        .ok_or_else(|| invalid(path, "no AppendedData"))?;
    let xml = std::str::from_utf8(&bytes[..pos]).map_err(|e| invalid(path, e))?;
    let underscore = bytes[pos..]
        .iter()
        .position(|&b| b == b'_')
        .ok_or_else(|| invalid(path, "AppendedData has no `_`"))?
        + pos;
    Ok((xml, &bytes[underscore + 1..]))
}

/// The raw bytes of the appended block at `offset`.
fn block<'a>(path: &Path, data: &'a [u8], offset: usize) -> io::Result<&'a [u8]> {
    let header = data
        .get(offset..offset + 8)
        .ok_or_else(|| invalid(path, "block header past the end"))?;
    let len = u64::from_le_bytes(header.try_into().unwrap()) as usize;
    data.get(offset + 8..offset + 8 + len)
        .ok_or_else(|| invalid(path, "block past the end"))
}

/// Decode a block of `Float64` or `Int32` values as f64.
fn decode(path: &Path, ty: &str, raw: &[u8]) -> io::Result<Vec<f64>> {
    match ty {
        "Float64" => Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()),
        "Int32" => Ok(raw
            .chunks_exact(4)
            .map(|c| i32::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect()),
        other => Err(invalid(path, format!("unsupported array type {other}"))),
    }
}

/// A minimal reader of the files [`write_vtu`] writes (appended raw, UInt64 headers),
/// for round-trip tests and tools: the points and the point-data array `field_name`
/// (`n * components` values; `Int32` arrays are converted to f64). Not a general VTU
/// reader. Errors (`InvalidData`, `NotFound` for a missing field) name the path.
pub fn read_vtu_points_and_field(
    path: &Path,
    field_name: &str,
) -> io::Result<(Vec<[f64; 3]>, Vec<f64>)> {
    let bytes = std::fs::read(path).map_err(|e| with_path(path, e))?;
    let (xml, data) = split_appended(path, &bytes)?;
    if !xml.contains("header_type=\"UInt64\"") {
        return Err(invalid(path, "expected header_type=\"UInt64\""));
    }
    let points_tag = xml
        .find("<Points>")
        .ok_or_else(|| invalid(path, "no <Points>"))?;
    let (pd_start, pd_end) = match (xml.find("<PointData>"), xml.find("</PointData>")) {
        (Some(a), Some(b)) => (a, b),
        _ => (0, 0),
    };
    let tags = data_array_tags(xml);
    let offset_of = |attrs: &[(String, String)]| -> io::Result<usize> {
        attr(attrs, "offset")
            .and_then(|o| o.parse().ok())
            .ok_or_else(|| invalid(path, "DataArray without a valid offset"))
    };

    let (_, pattrs) = tags
        .iter()
        .find(|(pos, _)| *pos > points_tag)
        .ok_or_else(|| invalid(path, "no points array"))?;
    let coords = decode(
        path,
        attr(pattrs, "type").unwrap_or(""),
        block(path, data, offset_of(pattrs)?)?,
    )?;
    if coords.len() % 3 != 0 {
        return Err(invalid(path, "points array length is not a multiple of 3"));
    }
    let points: Vec<[f64; 3]> = coords.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();

    let (_, fattrs) = tags
        .iter()
        .find(|(pos, a)| *pos > pd_start && *pos < pd_end && attr(a, "Name") == Some(field_name))
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::NotFound,
                format!("{}: no point-data array `{field_name}`", path.display()),
            )
        })?;
    let values = decode(
        path,
        attr(fattrs, "type").unwrap_or(""),
        block(path, data, offset_of(fattrs)?)?,
    )?;
    Ok((points, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_bit_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("000001.vtu");
        let n = 1000;
        let points: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                [
                    i as f64 * 1.0e-5 + 0.1,
                    (i as f64).sin(),
                    if i % 2 == 0 { -0.0 } else { 1e-300 },
                ]
            })
            .collect();
        let pressure: Vec<f64> = (0..n)
            .map(|i| 1.0e9 * (i as f64 * 0.37).cos() + f64::EPSILON)
            .collect();
        let velocity: Vec<f64> = (0..3 * n).map(|i| i as f64 / 7.0).collect();
        let body: Vec<i32> = (0..n).map(|i| (i % 3) as i32 - 1).collect();
        let fields = [
            VtuField {
                name: "pressure",
                components: 1,
                data: VtuData::F64(&pressure),
            },
            VtuField {
                name: "velocity",
                components: 3,
                data: VtuData::F64(&velocity),
            },
            VtuField {
                name: "body",
                components: 1,
                data: VtuData::I32(&body),
            },
            VtuField {
                name: "a<&\"b",
                components: 1,
                data: VtuData::F64(&pressure),
            },
        ];
        write_vtu(&path, &points, &fields, 1.25e-6).unwrap();

        let (p, v) = read_vtu_points_and_field(&path, "velocity").unwrap();
        assert_eq!(p.len(), n);
        for (a, b) in p.iter().zip(&points) {
            for k in 0..3 {
                assert_eq!(a[k].to_bits(), b[k].to_bits());
            }
        }
        assert!(v
            .iter()
            .zip(&velocity)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        let (_, pr) = read_vtu_points_and_field(&path, "pressure").unwrap();
        assert!(pr
            .iter()
            .zip(&pressure)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        let (_, bd) = read_vtu_points_and_field(&path, "body").unwrap();
        assert_eq!(bd, body.iter().map(|&b| b as f64).collect::<Vec<_>>());
        let (_, esc) = read_vtu_points_and_field(&path, "a<&\"b").unwrap();
        assert_eq!(esc.len(), n);
        assert_eq!(read_vtu_time(&path).unwrap(), 1.25e-6);
        let e = read_vtu_points_and_field(&path, "density").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        assert!(e.to_string().contains("000001.vtu"));
    }

    #[test]
    fn header_is_well_formed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.vtu");
        let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
        let d = [2.0, 3.0];
        write_vtu(
            &path,
            &points,
            &[VtuField {
                name: "density",
                components: 1,
                data: VtuData::F64(&d),
            }],
            0.0,
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let (xml, data) = split_appended(&path, &bytes).unwrap();
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\""));
        assert!(xml.contains("<Piece NumberOfPoints=\"2\" NumberOfCells=\"2\">"));
        assert!(xml.contains("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">0.0<"));
        // Blocks: density (8 + 16), points (8 + 48), connectivity, offsets (8 + 16 each), types (8 + 2).
        assert!(xml.contains(
            "Name=\"density\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\""
        ));
        assert!(xml.contains(
            "Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"24\""
        ));
        assert!(xml.contains("Name=\"connectivity\" format=\"appended\" offset=\"80\""));
        assert!(xml.contains("Name=\"offsets\" format=\"appended\" offset=\"104\""));
        assert!(xml.contains("Name=\"types\" format=\"appended\" offset=\"128\""));
        assert_eq!(&data[128..138], &[2, 0, 0, 0, 0, 0, 0, 0, 1, 1]);
        assert_eq!(
            &data[88..104],
            &[0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]
        );
        assert!(data[138..].starts_with(b"\n  </AppendedData>\n</VTKFile>\n"));
    }

    #[test]
    fn wrong_field_length_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.vtu");
        let d = [1.0, 2.0, 3.0];
        let e = write_vtu(
            &path,
            &[[0.0; 3], [1.0, 0.0, 0.0]],
            &[VtuField {
                name: "velocity",
                components: 3,
                data: VtuData::F64(&d),
            }],
            0.0,
        )
        .unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(e.to_string().contains("velocity"));
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    }

    #[test]
    fn empty_snapshot() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("e.vtu");
        write_vtu(
            &path,
            &[],
            &[VtuField {
                name: "p",
                components: 1,
                data: VtuData::F64(&[]),
            }],
            2.0,
        )
        .unwrap();
        let (p, v) = read_vtu_points_and_field(&path, "p").unwrap();
        assert!(p.is_empty() && v.is_empty());
    }
}
