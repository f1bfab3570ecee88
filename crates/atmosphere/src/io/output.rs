//! Writing output files safely.
//!
//! A regular file (or a new path) is written to a temporary file beside it
//! and renamed into place, so a failure never leaves half a file. Anything
//! else that already exists — a character device such as `/dev/null`, a
//! FIFO, a socket — is written through, never replaced: renaming over
//! `/dev/null` would turn the machine's sink into a regular file. A symlink
//! is followed: the file it points to is replaced atomically, or written
//! through if it is a device or FIFO. Block devices and folders are refused.
//!
//! [`OutputSet`] stages several files (the outputs of one frame) and puts
//! them in place only when all of them were written, so an error in the
//! last one leaves none of them behind.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// How an output path is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OutputKind {
    /// A regular file or a new path (at `path`, symlinks resolved): temp + rename.
    Replace { path: PathBuf },
    /// An existing device, FIFO or socket: opened and written in place.
    WriteThrough { path: PathBuf },
}

impl OutputKind {
    /// The path that will be written (symlinks resolved).
    pub fn path(&self) -> &Path {
        match self {
            OutputKind::Replace { path } | OutputKind::WriteThrough { path } => path,
        }
    }

    /// Whether the output is a regular file (so its extension matters).
    pub fn is_file(&self) -> bool {
        matches!(self, OutputKind::Replace { .. })
    }
}

fn refuse(path: &Path, reason: &str) -> Error {
    Error::io(path, std::io::Error::other(reason.to_string()))
}

/// Decides how `path` is written, without touching it. Errors for folders,
/// block devices, dangling symlinks and missing parent folders.
pub fn classify(path: &Path) -> Result<OutputKind> {
    use std::os::unix::fs::FileTypeExt;
    let meta = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(Error::io(path, e)),
        Ok(m) => Some(m),
    };
    let (path, meta) = match meta {
        Some(m) if m.file_type().is_symlink() => {
            let target = std::fs::canonicalize(path)
                .map_err(|_| refuse(path, "is a symlink to a missing file; refusing to write"))?;
            let m = std::fs::metadata(&target).map_err(|e| Error::io(&target, e))?;
            (target, Some(m))
        }
        m => (path.to_path_buf(), m),
    };
    let Some(meta) = meta else {
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            return Err(refuse(
                &path,
                &format!("folder `{}` does not exist", parent.display()),
            ));
        }
        return Ok(OutputKind::Replace { path });
    };
    let t = meta.file_type();
    if t.is_file() {
        Ok(OutputKind::Replace { path })
    } else if t.is_dir() {
        Err(refuse(&path, "is a folder, not a file"))
    } else if t.is_block_device() {
        Err(refuse(
            &path,
            "is a block device; refusing to write an image onto it",
        ))
    } else {
        // Character devices, FIFOs, sockets.
        Ok(OutputKind::WriteThrough { path })
    }
}

/// The temporary name beside `path` for this process.
fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// How long an output FIFO waits for a reader before the write fails.
pub const FIFO_READER_WAIT: std::time::Duration = std::time::Duration::from_secs(10);

/// Opens a device, FIFO or socket for writing. A FIFO's `open` blocks
/// until a reader comes, so it is opened without blocking, retried until
/// [`FIFO_READER_WAIT`], then made blocking again for the write.
fn open_for_writing(path: &Path) -> Result<std::fs::File> {
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let is_fifo = std::fs::metadata(path).is_ok_and(|m| m.file_type().is_fifo());
    if !is_fifo {
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, e));
    }
    let deadline = std::time::Instant::now() + FIFO_READER_WAIT;
    loop {
        let opened = std::fs::OpenOptions::new()
            .write(true)
            .custom_flags(libc::O_NONBLOCK)
            .open(path);
        match opened {
            Ok(f) => {
                use std::os::fd::AsRawFd;
                let fd = f.as_raw_fd();
                // SAFETY: fcntl on a descriptor this function owns.
                let cleared = unsafe {
                    let flags = libc::fcntl(fd, libc::F_GETFL);
                    flags >= 0 && libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK) == 0
                };
                if !cleared {
                    return Err(Error::io(path, std::io::Error::last_os_error()));
                }
                return Ok(f);
            }
            // ENXIO: no process has the FIFO open for reading yet.
            Err(e) if e.raw_os_error() == Some(libc::ENXIO) => {
                if std::time::Instant::now() >= deadline {
                    return Err(refuse(
                        path,
                        &format!(
                            "is a FIFO that no process read within {} s; start its reader first",
                            FIFO_READER_WAIT.as_secs()
                        ),
                    ));
                }
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            Err(e) => return Err(Error::io(path, e)),
        }
    }
}

fn write_through(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = open_for_writing(path)?;
    f.write_all(bytes)
        .and_then(|()| f.flush())
        .map_err(|e| Error::io(path, e))
}

/// Writes `bytes` to `path` by the rules of this module.
pub fn write_output(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut set = OutputSet::default();
    set.stage(path, bytes)?;
    set.commit()
}

struct Staged {
    kind: OutputKind,
    /// The written temporary file (Replace) or the bytes (WriteThrough).
    tmp: Option<PathBuf>,
    bytes: Option<Vec<u8>>,
}

/// Outputs staged for writing together: each regular file is written to a
/// temporary file at once, devices are written at commit, and the renames
/// come last. Dropped without [`OutputSet::commit`], it removes its
/// temporaries.
#[derive(Default)]
pub struct OutputSet {
    staged: Vec<Staged>,
}

impl OutputSet {
    /// Writes `bytes` for `path` to a temporary file (or keeps them for a
    /// device). The same regular file staged twice is an error.
    pub fn stage(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        let kind = classify(path)?;
        if let OutputKind::Replace { path: p } = &kind {
            let same = |s: &Staged| same_path(s.kind.path(), p);
            if self.staged.iter().any(same) {
                return Err(refuse(path, "is given as two outputs"));
            }
            let tmp = temporary_path(p);
            if let Err(e) = std::fs::write(&tmp, bytes) {
                let _ = std::fs::remove_file(&tmp);
                return Err(Error::io(p, e));
            }
            self.staged.push(Staged {
                kind,
                tmp: Some(tmp),
                bytes: None,
            });
        } else {
            self.staged.push(Staged {
                kind,
                tmp: None,
                bytes: Some(bytes.to_vec()),
            });
        }
        Ok(())
    }

    /// Puts everything in place: devices first (they are the ones that can
    /// still fail, e.g. `/dev/full`), then the renames.
    pub fn commit(mut self) -> Result<()> {
        for s in &self.staged {
            if let (OutputKind::WriteThrough { path }, Some(b)) = (&s.kind, &s.bytes) {
                write_through(path, b)?;
            }
        }
        for s in &mut self.staged {
            if let Some(tmp) = s.tmp.take() {
                let path = s.kind.path();
                std::fs::rename(&tmp, path).map_err(|e| {
                    let _ = std::fs::remove_file(&tmp);
                    Error::io(path, e)
                })?;
            }
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for s in &self.staged {
            if let Some(tmp) = &s.tmp {
                let _ = std::fs::remove_file(tmp);
            }
        }
    }
}

/// Whether two output paths name the same file: by identity where it
/// exists, else by absolute path (parent folder resolved).
pub fn same_path(a: &Path, b: &Path) -> bool {
    fn absolute(p: &Path) -> Option<PathBuf> {
        if let Ok(c) = std::fs::canonicalize(p) {
            return Some(c);
        }
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(std::fs::canonicalize(parent).ok()?.join(p.file_name()?))
    }
    match (absolute(a), absolute(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Whether `a` and `b` are one file: the same device and inode where both
/// exist (links, `..` and hard links see through), else the same absolute
/// path with the parent folder resolved.
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        (Err(_), Err(_)) => same_path(a, b),
        // One exists and the other does not: not the same file now.
        _ => false,
    }
}

/// Refuses an output that is one of the inputs (`outputs`, `inputs`: the
/// option that names each path, and the path). Writing it would destroy
/// what is being read: `composite --depth d.exr -o d.exr`. Devices and
/// FIFOs, written through and never replaced, may be both.
pub fn check_outputs_spare_inputs(
    outputs: &[(&str, &Path)],
    inputs: &[(&str, &Path)],
) -> Result<()> {
    for (out_name, out) in outputs {
        if !matches!(classify(out), Ok(OutputKind::Replace { .. })) {
            continue;
        }
        for (in_name, input) in inputs {
            if same_file(out, input) {
                return Err(Error::invalid(
                    *out_name,
                    format!(
                        "`{}` is the input {in_name} `{}`; writing it would destroy it (give another output path)",
                        out.display(),
                        input.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Removes the temporaries (`.NAME.tmpPID` / `.NAME.tmp-PID`) that a killed
/// process left in `dir`, once that process is gone. Returns how many were
/// removed. Linux only in effect: without `/proc` nothing is removed.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    if !Path::new("/proc/self").exists() {
        return 0;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_owner(&name) else {
            continue;
        };
        if pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists() {
            continue;
        }
        let p = e.path();
        let gone = if p.is_dir() {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        removed += gone.is_ok() as usize;
    }
    removed
}

/// The process id in a temporary's name `.NAME.tmpPID` or `.NAME.tmp-PID`.
fn temporary_owner(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    let (_, tail) = name.rsplit_once(".tmp")?;
    let digits = tail.strip_prefix('-').unwrap_or(tail);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_recognised() {
        assert_eq!(temporary_owner(".abc.tmp123"), Some(123));
        assert_eq!(temporary_owner(".x.png.tmp-77"), Some(77));
        assert_eq!(temporary_owner("abc.tmp123"), None);
        assert_eq!(temporary_owner(".abc.tmp"), None);
        assert_eq!(temporary_owner(".abc.tmpx1"), None);
    }
}
