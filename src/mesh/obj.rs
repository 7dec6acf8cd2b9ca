//! Wavefront OBJ loading through `tobj`, with every way a file can be wrong turned into a
//! one-line error that names the file (and the line, where one is known).

use super::Mesh;
use crate::{Error, Result};
use glam::{Vec2, Vec3};
use std::path::Path;

/// Files larger than this are refused before they are read.
pub const MAX_OBJ_BYTES: u64 = 256 * 1024 * 1024;

/// Loads a mesh from an OBJ file: all objects and groups merged, quads and n-gons triangulated
/// as fans, one index per vertex (positions split where normals or UVs differ).
pub fn load(path: &Path) -> Result<Mesh> {
    let meta =
        std::fs::metadata(path).map_err(|e| Error::input(path, format!("cannot read mesh: {}", io_reason(&e))))?;
    if meta.is_dir() {
        return Err(Error::input(path, "is a directory, not an OBJ file"));
    }
    if meta.len() > MAX_OBJ_BYTES {
        return Err(Error::input(
            path,
            format!(
                "is {} bytes, larger than the {} MiB limit for OBJ files",
                meta.len(),
                MAX_OBJ_BYTES >> 20
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::input(path, format!("cannot read mesh: {}", io_reason(&e))))?;
    parse(path, &bytes)
}

/// Parses OBJ text (`path` only names it in messages).
pub fn parse(path: &Path, bytes: &[u8]) -> Result<Mesh> {
    if bytes.contains(&0) {
        return Err(Error::input(path, "is not an OBJ file (it contains NUL bytes)"));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        Error::input(
            path,
            format!("is not an OBJ file (not UTF-8 text at byte {})", e.valid_up_to()),
        )
    })?;
    prescan(path, text)?;
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    // Materials are not used (the scene says how to shade), but a library the file names and
    // that is not there is worth a warning: the file may not be what its author exported.
    let dir = path.parent().unwrap_or(Path::new("."));
    // tobj takes the material loader as `Fn`, so the warnings it collects need a RefCell.
    let warnings = std::cell::RefCell::new(Vec::new());
    let (models, _materials) = tobj::load_obj_buf(&mut text.as_bytes(), &opts, |lib| {
        if !dir.join(lib).is_file() {
            warnings.borrow_mut().push(format!(
                "{}: mtllib {} not found (materials are not used)",
                path.display(),
                lib.display()
            ));
        }
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| Error::input(path, format!("malformed OBJ: {e}")))?;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let mut triangles = Vec::new();
    let (mut all_normals, mut all_uvs) = (true, true);
    for m in &models {
        let mesh = &m.mesh;
        let base = positions.len() as u64;
        let n = mesh.positions.len() / 3;
        positions.extend(mesh.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        all_normals &= mesh.normals.len() == 3 * n;
        all_uvs &= mesh.texcoords.len() == 2 * n;
        normals.extend(mesh.normals.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        uvs.extend(mesh.texcoords.chunks_exact(2).map(|p| Vec2::new(p[0], p[1])));
        for t in mesh.indices.chunks_exact(3) {
            let idx = [t[0], t[1], t[2]].map(|i| base + i as u64);
            if idx.iter().any(|&i| i > u32::MAX as u64) {
                return Err(Error::input(path, "has more vertices than a 32-bit index can address"));
            }
            triangles.push(idx.map(|i| i as u32));
        }
    }
    if triangles.is_empty() {
        return Err(Error::input(
            path,
            "has no faces (no `f` lines with three or more vertices)",
        ));
    }
    let name = path.display().to_string();
    let normals = all_normals.then_some(normals);
    let mut mesh = Mesh::new(name, positions, normals, all_uvs.then_some(uvs), triangles)?;
    mesh.warnings = warnings.into_inner();
    Ok(mesh)
}

/// Checks what tobj does not report with a line number: numbers that are not numbers or not
/// finite in `v`, `vn`, `vt`, and faces with fewer than three vertices.
fn prescan(path: &Path, text: &str) -> Result<()> {
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let (what, min, max) = match words.next() {
            Some("v") => ("vertex position", 3, 7),
            Some("vn") => ("normal", 3, 3),
            Some("vt") => ("texture coordinate", 1, 3),
            Some("f") => {
                let n = words.count();
                if n < 3 {
                    return Err(Error::input(
                        path,
                        format!("line {}: a face needs at least 3 vertices, this one has {n}", i + 1),
                    ));
                }
                continue;
            }
            _ => continue,
        };
        let mut count = 0;
        for w in words {
            count += 1;
            match w.parse::<f32>() {
                Ok(x) if x.is_finite() => {}
                Ok(_) => {
                    return Err(Error::input(
                        path,
                        format!("line {}: {what} `{w}` is not finite", i + 1),
                    ));
                }
                Err(_) => {
                    return Err(Error::input(
                        path,
                        format!("line {}: {what} `{w}` is not a number", i + 1),
                    ));
                }
            }
        }
        if count < min || count > max {
            return Err(Error::input(
                path,
                format!(
                    "line {}: a {what} has {min} to {max} numbers, this one has {count}",
                    i + 1
                ),
            ));
        }
    }
    Ok(())
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}
