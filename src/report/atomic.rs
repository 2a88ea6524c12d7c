use crate::RallyError;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` whole or not at all: a temporary file beside it, flushed, then
/// renamed over the target. A reader never sees a half-written file, and a failure leaves any
/// earlier file in place. Missing parent directories are created first.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RallyError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        std::fs::create_dir_all(dir)?;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        RallyError::io(path, e)
    })
}
