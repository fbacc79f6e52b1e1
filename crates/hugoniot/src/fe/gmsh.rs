//! Hexahedral meshes from Gmsh files (MSH format 4.1, ASCII or binary), read with the
//! `mshio` crate.
//!
//! The 8-node hexahedra (Gmsh element type 5) are kept and every other element (points,
//! lines, the boundary's quadrilaterals, tetrahedra, ...) is ignored. Gmsh numbers a
//! hexahedron's nodes as `hex` does (the face zeta = -1 counter-clockwise seen from
//! +zeta, then the face zeta = +1; the VTK order too), so the connectivity is taken as it
//! is. The nodes the hexahedra use are renumbered in the order they are first used;
//! coordinates are read as metres.

use super::hex;
use super::mesh::HexMesh;
use mshio::ElementType;
use std::collections::HashMap;
use std::path::Path;

/// Why a file gives no usable mesh.
#[derive(Debug, Clone, PartialEq)]
pub enum GmshError {
    /// The file cannot be read.
    Io(String),
    /// Not a Gmsh 4.1 file: another version (`version`, as its header gives it), or no
    /// header, or a malformed body (`reason`).
    Format {
        version: Option<String>,
        reason: String,
    },
    /// The file holds no 8-node hexahedron.
    NoHexahedra { others: usize },
    /// A hexahedron names a node the file does not define (`element`: its tag in the file).
    MissingNode { element: u64, node: u64 },
    /// A hexahedron is inverted or degenerate (`element`: its tag in the file; `ratio`: its
    /// smallest det J over its mean).
    Inverted { element: u64, ratio: f64 },
}

impl std::fmt::Display for GmshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GmshError::Io(e) => write!(f, "cannot read the mesh file: {e}"),
            GmshError::Format {
                version: Some(v),
                reason,
            } => write!(f, "not a Gmsh 4.1 mesh (format version {v}): {reason}"),
            GmshError::Format {
                version: None,
                reason,
            } => write!(f, "not a Gmsh 4.1 mesh: {reason}"),
            GmshError::NoHexahedra { others } => write!(
                f,
                "the mesh holds no 8-node hexahedron (Gmsh element type 5); it has {others} \
                 other element(s)"
            ),
            GmshError::MissingNode { element, node } => write!(
                f,
                "hexahedron {element} names node {node}, which the file does not define"
            ),
            GmshError::Inverted { element, ratio } => write!(
                f,
                "hexahedron {element} is inverted or degenerate (smallest det J over its \
                 mean {ratio:.3}): its nodes must follow Gmsh's hexahedron order"
            ),
        }
    }
}

impl std::error::Error for GmshError {}

/// Reads and checks the hexahedral mesh of a Gmsh file.
pub fn read(path: &Path) -> Result<HexMesh, GmshError> {
    let bytes = std::fs::read(path).map_err(|e| GmshError::Io(e.to_string()))?;
    parse(&bytes)
}

/// The hexahedral mesh of a Gmsh file's contents, every element checked (no inverted one).
pub fn parse(bytes: &[u8]) -> Result<HexMesh, GmshError> {
    check_header(bytes)?;
    let file = mshio::parse_msh_bytes(bytes).map_err(|e| GmshError::Format {
        version: Some("4.1".into()),
        reason: e
            .first_msh_error()
            .map_or_else(|| "malformed contents".into(), |k| k.to_string()),
    })?;
    // Node tag -> coordinates. A block whose tags are dense carries no map: `mshio` then
    // numbers its nodes on from the section's smallest tag, in the order of the file.
    let mut coords: HashMap<u64, [f64; 3]> = HashMap::new();
    if let Some(nodes) = &file.data.nodes {
        let mut next = nodes.min_node_tag;
        for block in &nodes.node_blocks {
            let tag_of: Vec<u64> = match &block.node_tags {
                Some(map) => {
                    let mut t = vec![0; block.nodes.len()];
                    for (&tag, &i) in map {
                        t[i] = tag;
                    }
                    t
                }
                None => (next..next + block.nodes.len() as u64).collect(),
            };
            next += block.nodes.len() as u64;
            for (n, tag) in block.nodes.iter().zip(tag_of) {
                coords.insert(tag, [n.x, n.y, n.z]);
            }
        }
    }
    let mut mesh = HexMesh::default();
    let mut index: HashMap<u64, u32> = HashMap::new();
    let mut tags = Vec::new();
    let mut others = 0;
    for block in file.data.elements.iter().flat_map(|e| &e.element_blocks) {
        if block.element_type != ElementType::Hex8 {
            others += block.elements.len();
            continue;
        }
        for el in &block.elements {
            if el.nodes.len() != 8 {
                return Err(GmshError::Format {
                    version: Some("4.1".into()),
                    reason: format!(
                        "hexahedron {} has {} nodes, not 8",
                        el.element_tag,
                        el.nodes.len()
                    ),
                });
            }
            let mut c = [0u32; 8];
            for (k, &tag) in el.nodes.iter().enumerate() {
                let Some(&x) = coords.get(&tag) else {
                    return Err(GmshError::MissingNode {
                        element: el.element_tag,
                        node: tag,
                    });
                };
                c[k] = *index.entry(tag).or_insert_with(|| {
                    mesh.nodes.push(x);
                    (mesh.nodes.len() - 1) as u32
                });
            }
            mesh.elements.push(c);
            tags.push(el.element_tag);
        }
    }
    if mesh.elements.is_empty() {
        return Err(GmshError::NoHexahedra { others });
    }
    for (e, &tag) in tags.iter().enumerate() {
        let g = hex::geometry(&mesh.element_nodes(e));
        if !(g.min_jacobian_ratio > 0.0 && g.volume > 0.0) {
            return Err(GmshError::Inverted {
                element: tag,
                ratio: g.min_jacobian_ratio,
            });
        }
    }
    Ok(mesh)
}

/// The `$MeshFormat` header: present, and of version 4.1 (so that a Gmsh 2 file or any
/// other text is named as such rather than by a parser's message).
fn check_header(bytes: &[u8]) -> Result<(), GmshError> {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(256)]);
    let mut lines = head.lines().map(str::trim);
    if lines.next() != Some("$MeshFormat") {
        return Err(GmshError::Format {
            version: None,
            reason: "the file does not begin with `$MeshFormat`".into(),
        });
    }
    let version = lines
        .next()
        .and_then(|l| l.split_whitespace().next())
        .unwrap_or("")
        .to_string();
    if version != "4.1" {
        let reason = if version.starts_with('2') {
            "a Gmsh 2 file: export it as MSH 4.1 (Gmsh option -format msh41)"
        } else {
            "only format version 4.1 is read (Gmsh option -format msh41)"
        };
        return Err(GmshError::Format {
            version: Some(version),
            reason: reason.into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_named() {
        let e = parse(b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n").unwrap_err();
        assert!(e.to_string().contains("Gmsh 2"), "{e}");
        let e = parse(b"solid cube\nfacet normal 0 0 1\n").unwrap_err();
        assert!(e.to_string().contains("$MeshFormat"), "{e}");
    }
}
