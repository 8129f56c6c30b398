//! Outputs that appear whole or not at all. Every file the command line writes is built
//! under a temporary name in the target's directory, flushed and fsync'd, then renamed
//! over the target; a directory (a report) is built as a sibling and swapped in. Until
//! then the target keeps its old content, whether the run fails, the disk fills or
//! Ctrl-C arrives: [`remove_on_interrupt`] deletes the temporaries and exits.

use std::collections::HashSet;
use std::ffi::OsString;
use std::fs::{File, Permissions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tempfile::{NamedTempFile, TempDir};

/// Temporaries not yet renamed into place (a renamed one is left in the list until its
/// guard drops; deleting its old name then finds nothing). Renames take this lock, so an
/// interrupt sees each output before its rename or after, never between the two of a swap.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Exit code after SIGINT, as shells report it (128 + 2).
const EXIT_INTERRUPTED: i32 = 130;

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// A temporary listed in [`PENDING`] while this lives.
struct Registered(PathBuf);

impl Registered {
    /// Creates a temporary with `make` and lists it, under the lock: an interrupt then
    /// either comes first (and nothing is created) or finds it listed.
    fn create<T>(make: impl FnOnce() -> io::Result<T>, path: impl Fn(&T) -> &Path) -> io::Result<(T, Registered)> {
        let mut pending = pending();
        let made = make()?;
        let path = path(&made).to_path_buf();
        pending.push(path.clone());
        Ok((made, Registered(path)))
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        pending().retain(|p| p != &self.0);
    }
}

/// On SIGINT, SIGTERM or SIGHUP: delete the unfinished outputs and exit with 130. For the
/// command line only (a library inside a host process must not take its signals).
pub fn remove_on_interrupt() {
    // The handler runs in ctrlc's own thread, not in signal context: it may lock and delete.
    let installed = ctrlc::set_handler(|| {
        let pending = pending();
        for path in pending.iter() {
            if path.is_dir() {
                std::fs::remove_dir_all(path).ok();
            } else {
                std::fs::remove_file(path).ok();
            }
        }
        eprintln!("interrupted: unfinished outputs removed");
        std::process::exit(EXIT_INTERRUPTED);
    });
    if let Err(e) = installed {
        eprintln!("warning: cannot handle Ctrl-C ({e}); an interrupted run may leave temporary files");
    }
}

/// Where writing `path` lands: an existing target with its symlinks resolved (a link keeps
/// pointing at the new content), otherwise the canonical directory joined with the name.
pub fn resolve(path: &Path) -> PathBuf {
    if let Ok(real) = path.canonicalize() {
        return real;
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (dir.canonicalize(), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// True when `a` and `b` name the same file or directory, through any links or spelling
/// (same device and inode), or would once written (same resolved path).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => resolve(a) == resolve(b),
    }
}

/// True when `path` (a file or directory) lies inside directory `dir`, or is `dir`.
pub fn is_within(path: &Path, dir: &Path) -> bool {
    resolve(path).starts_with(resolve(dir))
}

fn parent_of(target: &Path) -> &Path {
    target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// ".name." as the prefix of a temporary beside `target`: hidden, and says whose it is.
fn prefix(target: &Path) -> OsString {
    let mut p = OsString::from(".");
    p.push(target.file_name().unwrap_or_default());
    p.push(".");
    p
}

/// Makes a completed rename durable: without the directory's fsync a crash may forget it.
fn sync_dir(dir: &Path) -> io::Result<()> {
    File::open(dir)?.sync_all()
}

/// A file being written; it replaces `target` on [`AtomicFile::commit`], never earlier.
/// A target that is a device or pipe (`/dev/stdout`, `/dev/null`, a FIFO) cannot be
/// replaced and is written directly.
pub struct AtomicFile {
    sink: Sink,
    target: PathBuf,
}

enum Sink {
    Temp(BufWriter<NamedTempFile>, Registered),
    Direct(BufWriter<File>),
}

impl AtomicFile {
    pub fn create(target: &Path) -> io::Result<AtomicFile> {
        let target = resolve(target);
        match std::fs::metadata(&target) {
            Ok(m) if m.is_dir() => return Err(io::Error::new(io::ErrorKind::IsADirectory, "is a directory")),
            Ok(m) if !m.is_file() => {
                let file = std::fs::OpenOptions::new().write(true).open(&target)?;
                return Ok(AtomicFile { sink: Sink::Direct(BufWriter::new(file)), target });
            }
            _ => {}
        }
        // 0o666 less the umask, as File::create would: NamedTempFile's default is 0o600.
        let (temp, registered) = Registered::create(
            || {
                tempfile::Builder::new()
                    .prefix(&prefix(&target))
                    .suffix(".tmp")
                    .permissions(Permissions::from_mode(0o666))
                    .tempfile_in(parent_of(&target))
            },
            |t| t.path(),
        )?;
        Ok(AtomicFile { sink: Sink::Temp(BufWriter::with_capacity(1 << 16, temp), registered), target })
    }

    /// Flushes, fsyncs and renames over the target.
    pub fn commit(self) -> io::Result<()> {
        let (writer, _registered) = match self.sink {
            Sink::Temp(writer, registered) => (writer, registered),
            Sink::Direct(mut writer) => return writer.flush(),
        };
        let temp = writer.into_inner().map_err(|e| e.into_error())?;
        temp.as_file().sync_all()?;
        {
            let _renaming = pending();
            temp.persist(&self.target).map_err(|e| e.error)?;
        }
        sync_dir(parent_of(&self.target))
    }

    fn writer(&mut self) -> &mut dyn WriteSeek {
        match &mut self.sink {
            Sink::Temp(w, _) => w,
            Sink::Direct(w) => w,
        }
    }
}

trait WriteSeek: Write + Seek {}
impl<T: Write + Seek> WriteSeek for T {}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer().write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.writer().flush()
    }
}

/// For writers that patch what they wrote (a zip archive's headers).
impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.writer().seek(pos)
    }
}

/// Writes `content` to `target` atomically.
pub fn write(target: &Path, content: impl AsRef<[u8]>) -> io::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.write_all(content.as_ref())?;
    file.commit()
}

/// A directory being built; it replaces `target` on [`AtomicDir::commit`], never earlier.
pub struct AtomicDir {
    temp: TempDir,
    target: PathBuf,
    _registered: Registered,
}

impl AtomicDir {
    /// A fresh empty directory beside `target` (whose parents are created).
    pub fn create(target: &Path) -> io::Result<AtomicDir> {
        let target = resolve(target);
        let parent = parent_of(&target);
        std::fs::create_dir_all(parent)?;
        let (temp, registered) = Registered::create(
            || tempfile::Builder::new().prefix(&prefix(&target)).suffix(".tmp").permissions(Permissions::from_mode(0o777)).tempdir_in(parent),
            |t| t.path(),
        )?;
        Ok(AtomicDir { temp, target, _registered: registered })
    }

    /// Where to write the directory's files.
    pub fn path(&self) -> &Path {
        self.temp.path()
    }

    /// Swaps the built directory in place of the target; the old one and everything in it
    /// goes. Every file is fsync'd first.
    pub fn commit(self) -> io::Result<()> {
        let AtomicDir { temp, target, _registered } = self;
        for entry in std::fs::read_dir(temp.path())? {
            File::open(entry?.path())?.sync_all()?;
        }
        sync_dir(temp.path())?;
        let parent = parent_of(&target).to_path_buf();
        let renaming = pending();
        // The old directory moves onto an empty sibling first (rename replaces an empty
        // directory), so a failure between the renames can move it back.
        let old = if target.exists() {
            let old = tempfile::Builder::new().prefix(&prefix(&target)).suffix(".old").tempdir_in(&parent)?.keep();
            if let Err(e) = std::fs::rename(&target, &old) {
                std::fs::remove_dir(&old).ok();
                return Err(e);
            }
            Some(old)
        } else {
            None
        };
        let built = temp.keep();
        if let Err(e) = std::fs::rename(&built, &target) {
            if let Some(old) = &old {
                std::fs::rename(old, &target).ok();
            }
            std::fs::remove_dir_all(&built).ok();
            return Err(e);
        }
        if let Some(old) = old {
            std::fs::remove_dir_all(old)?;
        }
        drop(renaming);
        sync_dir(&parent)
    }
}

/// Entries of directory `dir` whose names are not in `known`: what replacing `dir` by a new
/// report would delete that no report wrote. Empty when `dir` does not exist.
pub fn foreign_entries(dir: &Path, known: &[&str]) -> io::Result<Vec<String>> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(e),
    };
    let known: HashSet<&str> = known.iter().copied().collect();
    let mut foreign = vec![];
    for entry in entries {
        let name = entry?.file_name().to_string_lossy().into_owned();
        if !known.contains(name.as_str()) {
            foreign.push(name);
        }
    }
    foreign.sort();
    Ok(foreign)
}
