//! Writing meshes as Wavefront OBJ, byte for byte the same on every run and platform: fixed
//! decimal places (Rust's float formatting is exact and platform-independent), one `vt` per
//! vertex, `vn` only where asked, faces as `v/vt[/vn]`.

use super::Mesh;
use std::fmt::Write as _;

/// The OBJ text of `mesh`, with `header` as comment lines at the top.
pub fn to_obj(mesh: &Mesh, header: &str, normals: bool) -> String {
    let mut s = String::with_capacity(mesh.vertices.len() * 64 + mesh.triangles.len() * 40);
    for line in header.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(
        s,
        "# {} vertices, {} triangles",
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    let _ = writeln!(s, "o {}", mesh.name.trim_start_matches("builtin:"));
    // `+ 0.0` turns −0 into 0, so no file ever says "-0.00000".
    for v in &mesh.vertices {
        let p = v.position;
        let _ = writeln!(s, "v {:.5} {:.5} {:.5}", p.x + 0.0, p.y + 0.0, p.z + 0.0);
    }
    for v in &mesh.vertices {
        let _ = writeln!(s, "vt {:.6} {:.6}", v.uv.x + 0.0, v.uv.y + 0.0);
    }
    if normals {
        for v in &mesh.vertices {
            let n = v.normal;
            let _ = writeln!(s, "vn {:.5} {:.5} {:.5}", n.x + 0.0, n.y + 0.0, n.z + 0.0);
        }
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        if normals {
            let _ = writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
        } else {
            let _ = writeln!(s, "f {a}/{a} {b}/{b} {c}/{c}");
        }
    }
    s
}
