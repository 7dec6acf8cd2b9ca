//! Output files are written to a temporary file in the destination folder and renamed into
//! place, so an error or an interrupt never leaves a half-written PNG behind (the temporary file
//! is removed when it is dropped).

use crate::{Error, Result};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` produced by `fill` to `path` atomically (same-folder temporary + rename).
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if path.is_dir() {
        return Err(Error::output(path, "is a directory"));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(Error::output(path, format!("folder {} does not exist", dir.display())));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".woven-").suffix(".tmp");
    // A temporary file is private (0600) by default; the renamed output should be an ordinary
    // file, 0666 less the user's umask, like any file a program creates.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| Error::output(path, e))?;
    {
        let mut buf = std::io::BufWriter::new(tmp.as_file_mut());
        fill(&mut buf).map_err(|e| Error::output(path, e))?;
        buf.flush().map_err(|e| Error::output(path, e))?;
    }
    tmp.persist(path).map_err(|e| Error::output(path, e.error))?;
    Ok(())
}

/// Encodes an 8-bit RGB image as PNG and writes it atomically.
pub fn write_png(path: &Path, img: &image::RgbImage) -> Result<()> {
    let bytes = png_bytes(img);
    write_atomic(path, |w| w.write_all(&bytes))
}

/// PNG bytes of an image (for byte-level determinism checks without touching the disk).
pub fn png_bytes(img: &image::RgbImage) -> Vec<u8> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .expect("encoding a PNG into memory cannot fail");
    bytes
}
