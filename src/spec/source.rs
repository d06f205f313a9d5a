//! Reading a spec file: only a regular file, at most [`MAX_SPEC_BYTES`], valid UTF-8 (an
//! invalid byte is reported with its line and column). A FIFO, a device or a directory is
//! refused before anything blocks on it.

use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use super::SpecError;

/// The largest spec file read: a pipeline spec is a few kilobytes.
pub const MAX_SPEC_BYTES: u64 = 16 * 1024 * 1024;

/// The text of the spec file at `path`.
pub(super) fn read(path: &Path) -> Result<String, SpecError> {
    let fail = |message: String| SpecError::file(path, message);
    // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the open file.
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| fail(format!("cannot read the spec: {e}")))?;
    let meta = file
        .metadata()
        .map_err(|e| fail(format!("cannot read the spec: {e}")))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "cannot read the spec: {} is not a regular file; expected a YAML file",
            kind(&meta)
        )));
    }
    let mut bytes = Vec::new();
    file.by_ref()
        .take(MAX_SPEC_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read the spec: {e}")))?;
    if bytes.len() as u64 > MAX_SPEC_BYTES {
        return Err(fail(format!(
            "the file is larger than {} MiB; a pipeline spec is a few kilobytes (is this the right file?)",
            MAX_SPEC_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| invalid_utf8(path, e.as_bytes(), e.utf8_error()))
}

/// What a non-regular file is, for the message.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a named pipe (FIFO)"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "this file"
    }
}

/// The line and column (1-based, in characters) of the first invalid byte.
fn invalid_utf8(path: &Path, bytes: &[u8], e: std::str::Utf8Error) -> SpecError {
    let good = &bytes[..e.valid_up_to()];
    // The valid prefix is UTF-8 by definition.
    let before = std::str::from_utf8(good).unwrap_or_default();
    let line = before.matches('\n').count() as u64 + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u64 + 1;
    let byte = bytes[e.valid_up_to()];
    SpecError {
        file: path.to_path_buf(),
        line: Some(line),
        column: Some(column),
        field: None,
        message: format!("invalid UTF-8 (byte 0x{byte:02x}); expected a UTF-8 text file"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_utf8_is_located() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("s.yaml");
        std::fs::write(&p, b"name: t\nwing: ab\xffc\n").unwrap();
        let e = read(&p).unwrap_err();
        assert_eq!((e.line, e.column), (Some(2), Some(9)), "{e}");
        assert!(e.message.contains("0xff"), "{e}");
    }

    #[test]
    fn directories_and_fifos_are_refused_without_blocking() {
        let d = tempfile::tempdir().unwrap();
        let e = read(d.path()).unwrap_err();
        assert!(e.message.contains("a directory"), "{e}");
        let fifo = d.path().join("pipe.yaml");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: plain mkfifo(3) on a path we own.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let e = read(&fifo).unwrap_err();
        assert!(e.message.contains("FIFO"), "{e}");
    }

    #[test]
    fn oversized_files_are_refused() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("big.yaml");
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(MAX_SPEC_BYTES + 1).unwrap();
        let e = read(&p).unwrap_err();
        assert!(e.message.contains("larger than 16 MiB"), "{e}");
    }
}
