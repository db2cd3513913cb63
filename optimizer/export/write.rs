//! Writing output files and directories, the one place that does it (every command's files
//! go through here):
//!
//! - `-` is standard output;
//! - a path that names one of this process's open descriptors (`/dev/stdout`, `/dev/stderr`,
//!   `/dev/fd/N`, `/proc/self/fd/N`, directly or through links) is written through that
//!   descriptor, so that a shell's `>> log.txt` or pipe gets the bytes where it expects them
//!   (never replacing the file a redirect opened, never writing from its start); descriptor 1
//!   is standard output, as `-`;
//! - a regular file that standard output or error is redirected to is refused (the output
//!   and the redirect would overwrite each other);
//! - a path that names a device, a FIFO or a socket (after following symlinks) is written to
//!   directly, as a stream: it is never replaced;
//! - anything else is a regular file, written atomically: a temporary sibling of the file the
//!   path resolves to (through any symlinks, so a link stays a link), flushed, then renamed
//!   over it; on any failure the temporary is removed and the old file is left as it was;
//! - an output directory is built complete in a fresh sibling directory, then swapped in with
//!   one rename (`renameat2(RENAME_EXCHANGE)` where an old one exists). An existing directory
//!   is replaced only when it is empty or was written by cabledamp (it holds [`MARKER`], which
//!   lists the files that run wrote) and holds nothing else (a file a user added is refused by
//!   name), and only when it can be removed; any other non-empty directory is refused, and so
//!   is the current directory or one above it. Concurrent runs into one directory each swap in
//!   a whole directory of their own, so the result is one run's output, never a mixture (the
//!   second of two first runs exchanges the first's output away, as a later run would).
//!
//! Every path is checked before the computation that produces its contents ([`Staged::create`],
//! [`OutputDir::prepare`]), so that bad output paths fail fast and nothing is left behind.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

/// The file an output directory of cabledamp holds (it says which command wrote it).
pub const MARKER: &str = ".cabledamp-output";

/// Prefix of the temporary siblings (`.NAME.cabledamp-tmp-PID-N`).
const TEMP_TAG: &str = ".cabledamp-tmp-";

/// Why an output could not be written; names the path.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {what}")]
pub struct OutputError {
    /// The path as the user gave it (or the file inside an output directory).
    pub path: String,
    /// What went wrong.
    pub what: String,
}

impl OutputError {
    fn new(path: &Path, what: impl Into<String>) -> Self {
        Self {
            path: path.display().to_string(),
            what: what.into(),
        }
    }

    fn io(path: &Path, doing: &str, e: io::Error) -> Self {
        Self::new(path, format!("{doing}: {e}"))
    }
}

/// Where a path's bytes go.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Target {
    /// Standard output.
    Stdout,
    /// One of this process's open descriptors: written through a duplicate of it.
    Descriptor(i32),
    /// A device, FIFO or socket: streamed to.
    Stream(PathBuf),
    /// A regular file (existing or not), after following symlinks: replaced atomically.
    Regular(PathBuf),
}

/// The descriptor a path names, if it is one of this process's: `/dev/stdin|stdout|stderr`,
/// `/dev/fd/N`, `/proc/self/fd/N`, `/proc/thread-self/fd/N`, `/proc/PID/fd/N` (PID ours).
fn descriptor_of(path: &Path) -> Option<i32> {
    let text = path.to_str()?;
    match text {
        "/dev/stdin" => return Some(0),
        "/dev/stdout" => return Some(1),
        "/dev/stderr" => return Some(2),
        _ => {}
    }
    let ours = format!("/proc/{}/fd/", std::process::id());
    let rest = [
        "/dev/fd/",
        "/proc/self/fd/",
        "/proc/thread-self/fd/",
        ours.as_str(),
    ]
    .iter()
    .find_map(|prefix| text.strip_prefix(prefix))?;
    rest.parse().ok().filter(|fd| *fd >= 0)
}

/// The descriptor a path or any link on its way names ([`descriptor_of`]).
fn descriptor_along(path: &Path) -> Option<i32> {
    let mut found = None;
    let _ = walk_links(path, |hop| {
        found = descriptor_of(hop);
        found.is_some()
    });
    found
}

/// Follows symlinks to the file a path finally names (which need not exist).
fn follow_links(path: &Path) -> io::Result<PathBuf> {
    walk_links(path, |_| false)
}

/// Follows symlinks from `path`, showing `stop` each path on the way (the given one first):
/// returns where `stop` said yes, or the file the chain finally names.
fn walk_links(path: &Path, mut stop: impl FnMut(&Path) -> bool) -> io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        if stop(&current) {
            return Ok(current);
        }
        match fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

fn resolve(path: &Path) -> Result<Target, OutputError> {
    if path.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    match descriptor_along(path) {
        Some(1) => return Ok(Target::Stdout),
        Some(fd) => return Ok(Target::Descriptor(fd)),
        None => {}
    }
    let target = follow_links(path).map_err(|e| OutputError::io(path, "resolving", e))?;
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => Err(OutputError::new(path, "is a directory, not a file")),
        Ok(m) if m.is_file() && is_standard_stream(&m) => Err(OutputError::new(
            path,
            "is the file standard output or error is redirected to: the two would overwrite each other; give another path, or `-` for standard output",
        )),
        Ok(m) if m.is_file() => Ok(Target::Regular(target)),
        Ok(_) => Ok(Target::Stream(target)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let parent = parent_of(&target);
            match fs::metadata(&parent) {
                Ok(m) if m.is_dir() => Ok(Target::Regular(target)),
                Ok(_) => Err(OutputError::new(
                    path,
                    format!("{} is not a directory", parent.display()),
                )),
                Err(e) => Err(OutputError::io(
                    path,
                    &format!("its directory {}", parent.display()),
                    e,
                )),
            }
        }
        Err(e) => Err(OutputError::io(path, "checking", e)),
    }
}

/// Whether `m` is the file this process's standard output or error goes to (a shell
/// redirect), by device and inode.
fn is_standard_stream(m: &fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    ["/proc/self/fd/1", "/proc/self/fd/2"].iter().any(|fd| {
        fs::metadata(fd).is_ok_and(|s| s.is_file() && s.dev() == m.dev() && s.ino() == m.ino())
    })
}

/// Whether two output paths name one file (after links; by device and inode where it
/// exists, else by the absolute path it would have).
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let (Ok(ta), Ok(tb)) = (follow_links(a), follow_links(b)) else {
        return false;
    };
    match (fs::metadata(&ta), fs::metadata(&tb)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => matches!((absolute(&ta), absolute(&tb)), (Ok(x), Ok(y)) if x == y),
    }
}

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A file of its own on this process's descriptor `fd`, open for writing (a duplicate, so
/// that closing it leaves the descriptor open).
fn duplicate(fd: i32) -> io::Result<File> {
    use std::os::fd::FromRawFd;
    // SAFETY: dup has no memory effects; a valid result is a descriptor this process owns.
    let copy = unsafe { libc::dup(fd) };
    if copy < 0 {
        return Err(io::Error::last_os_error());
    }
    // SAFETY: `copy` is a fresh descriptor owned by nothing else.
    Ok(unsafe { File::from_raw_fd(copy) })
}

/// The stem of `target`'s temporary siblings: its name, or for a name too long to carry the
/// temporary's suffix within a file name's 255 bytes, its first 120 bytes and a hash of the
/// whole.
fn temp_stem(target: &Path) -> String {
    use std::hash::{Hash, Hasher};
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    if name.len() <= 160 {
        return name;
    }
    let mut cut = 120;
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    name.hash(&mut h);
    format!("{}~{:016x}", &name[..cut], h.finish())
}

/// A fresh name for a temporary sibling of `target`.
fn temp_sibling(target: &Path) -> PathBuf {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    let stem = temp_stem(target);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent_of(target).join(format!(".{stem}{TEMP_TAG}{}-{n}", std::process::id()))
}

/// Removes temporary siblings of `target` that processes no longer running left behind (a
/// run killed mid-write cannot clean up after itself). Linux only: elsewhere nothing is
/// removed.
fn remove_stale_siblings(target: &Path) {
    if target.file_name().is_none() || !Path::new("/proc/self").exists() {
        return;
    }
    let prefix = format!(".{}{TEMP_TAG}", temp_stem(target));
    let Ok(entries) = fs::read_dir(parent_of(target)) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&prefix) else {
            continue;
        };
        let pid = rest.split('-').next().unwrap_or("");
        if !pid.is_empty()
            && pid.chars().all(|c| c.is_ascii_digit())
            && !Path::new("/proc").join(pid).exists()
        {
            let path = entry.path();
            let _ = if path.is_dir() {
                fs::remove_dir_all(&path)
            } else {
                fs::remove_file(&path)
            };
        }
    }
}

enum Sink {
    Stdout(io::Stdout),
    File(BufWriter<File>),
}

/// One output file being written: staged to a temporary sibling (a regular file), or
/// streamed (stdout, a device, a FIFO). [`Staged::commit`] makes it final; dropped without a
/// commit, a staged file leaves no trace.
pub struct Staged {
    path: PathBuf,
    target: Target,
    temp: Option<PathBuf>,
    sink: Option<Sink>,
}

impl Staged {
    /// Checks `path` and opens it for writing (a temporary sibling for a regular file).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let target = resolve(path)?;
        let (temp, sink) = match &target {
            Target::Stdout => (None, Sink::Stdout(io::stdout())),
            Target::Descriptor(fd) => {
                let f = duplicate(*fd).map_err(|e| OutputError::io(path, "opening", e))?;
                (None, Sink::File(BufWriter::new(f)))
            }
            Target::Stream(p) => {
                let f = fs::OpenOptions::new()
                    .write(true)
                    .open(p)
                    .map_err(|e| OutputError::io(path, "opening", e))?;
                (None, Sink::File(BufWriter::new(f)))
            }
            Target::Regular(p) => {
                remove_stale_siblings(p);
                let temp = temp_sibling(p);
                let f = File::create(&temp).map_err(|e| {
                    OutputError::io(path, &format!("creating {}", temp.display()), e)
                })?;
                (Some(temp), Sink::File(BufWriter::new(f)))
            }
        };
        Ok(Self {
            path: path.to_path_buf(),
            target,
            temp,
            sink: Some(sink),
        })
    }

    /// Whether the output goes to standard output.
    pub fn is_stdout(&self) -> bool {
        self.target == Target::Stdout
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut dyn Write {
        match self.sink.as_mut().expect("open until committed") {
            Sink::Stdout(s) => s,
            Sink::File(f) => f,
        }
    }

    /// Writes all of `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.writer()
            .write_all(bytes)
            .map_err(|e| OutputError::io(&path, "writing", e))
    }

    /// Flushes and makes the file final (the rename of a staged file).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let sink = self.sink.take().expect("open until committed");
        let fail = |doing: &str, e: io::Error| OutputError::io(&self.path, doing, e);
        match sink {
            Sink::Stdout(mut s) => s.flush().map_err(|e| fail("writing", e))?,
            Sink::File(f) => {
                let file = f
                    .into_inner()
                    .map_err(|e| fail("writing", e.into_error()))?;
                if self.temp.is_some() {
                    file.sync_all().map_err(|e| fail("flushing", e))?;
                }
            }
        }
        if let (Some(temp), Target::Regular(target)) = (&self.temp, &self.target) {
            fs::rename(temp, target).map_err(|e| fail("replacing", e))?;
            self.temp = None;
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(temp) = &self.temp {
            self.sink = None;
            let _ = fs::remove_file(temp);
        }
    }
}

/// Writes several files as one step: every path checked and staged first, every content
/// written, then all committed; nothing is replaced if any stage fails.
pub fn write_files(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    let mut staged = files
        .iter()
        .map(|(path, _)| Staged::create(path))
        .collect::<Result<Vec<_>, _>>()?;
    for (s, (_, bytes)) in staged.iter_mut().zip(files) {
        s.write_all(bytes)?;
    }
    for s in staged {
        s.commit()?;
    }
    Ok(())
}

/// An output directory, checked and staged before the computation that fills it.
pub struct OutputDir {
    dir: PathBuf,
    target: PathBuf,
    temp: Option<PathBuf>,
}

impl OutputDir {
    /// Checks `dir` (new, empty, or an earlier output of cabledamp that holds only what that
    /// run wrote and can be removed; its parent writable; not the current directory or one
    /// above it) and creates the fresh sibling the output is built in.
    pub fn prepare(dir: &Path) -> Result<Self, OutputError> {
        let target = follow_links(dir).map_err(|e| OutputError::io(dir, "resolving", e))?;
        let target = absolute(&target).map_err(|e| OutputError::io(dir, "resolving", e))?;
        if target.file_name().is_none() {
            return Err(OutputError::new(
                dir,
                "is the root directory: give a new directory",
            ));
        }
        if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize)
            && cwd.starts_with(&target)
        {
            return Err(OutputError::new(
                dir,
                "is the current directory or one above it, which an output cannot replace: give a new directory",
            ));
        }
        match fs::metadata(&target) {
            Ok(m) if !m.is_dir() => {
                return Err(OutputError::new(dir, "exists and is not a directory"));
            }
            Ok(_) => check_replaceable(dir, &target)?,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(OutputError::io(dir, "checking", e)),
        }
        remove_stale_siblings(&target);
        let temp = temp_sibling(&target);
        fs::create_dir(&temp).map_err(|e| {
            OutputError::io(
                dir,
                &format!("creating the output beside it ({})", temp.display()),
                e,
            )
        })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            target,
            temp: Some(temp),
        })
    }

    /// Writes `files` (names inside the directory) and the marker, then swaps the directory
    /// in. `marker` is the marker file's text (the command line).
    pub fn write(mut self, files: &[(String, Vec<u8>)], marker: &str) -> Result<(), OutputError> {
        let temp = self.temp.clone().expect("staged until written");
        let mut names = std::collections::BTreeSet::new();
        let listing: String = files.iter().map(|(name, _)| format!("{name}\n")).collect();
        for (name, bytes) in files.iter().chain(std::iter::once(&(
            MARKER.to_string(),
            format!("{marker}\n{MARKER_FILES}\n{listing}").into_bytes(),
        ))) {
            let path = self.dir.join(name);
            if name.contains('/') || name.starts_with('.') && name != MARKER || !names.insert(name)
            {
                return Err(OutputError::new(&path, "is not a plain, unique file name"));
            }
            let write = || -> io::Result<()> {
                let mut f = File::create(temp.join(name))?;
                f.write_all(bytes)?;
                f.sync_all()
            };
            write().map_err(|e| OutputError::io(&path, "writing", e))?;
        }
        swap_in(&temp, &self.target).map_err(|e| OutputError::io(&self.dir, "replacing", e))?;
        self.temp = None;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if let Some(temp) = &self.temp {
            let _ = fs::remove_dir_all(temp);
        }
    }
}

/// `path` made absolute without following its last component: canonical where it exists,
/// else its canonical parent joined with its name.
fn absolute(path: &Path) -> io::Result<PathBuf> {
    match fs::canonicalize(path) {
        Ok(p) => Ok(p),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let parent = fs::canonicalize(parent_of(path))?;
            Ok(match path.file_name() {
                Some(name) => parent.join(name),
                None => parent,
            })
        }
        Err(e) => Err(e),
    }
}

/// The names an output directory's [`MARKER`] lists as its run's files (None: a marker of an
/// earlier version, which lists none).
fn listed_files(marker: &str) -> Option<std::collections::BTreeSet<String>> {
    let mut lines = marker.lines();
    lines.find(|l| *l == MARKER_FILES)?;
    Some(lines.map(str::to_string).collect())
}

/// The line of [`MARKER`] after which the run's files are listed, one a line.
const MARKER_FILES: &str = "files:";

/// An existing directory `target` (given as `dir`) may be replaced: empty, or cabledamp's
/// output holding nothing but what its marker lists, and removable (writable).
fn check_replaceable(dir: &Path, target: &Path) -> Result<(), OutputError> {
    let entries: Vec<String> = fs::read_dir(target)
        .map_err(|e| OutputError::io(dir, "reading", e))?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    let marker = target.join(MARKER);
    if !marker.is_file() {
        return Err(OutputError::new(
            dir,
            "holds files cabledamp did not write; give a new or empty directory (cabledamp replaces only directories it wrote itself)",
        ));
    }
    let text = fs::read_to_string(&marker).map_err(|e| OutputError::io(&marker, "reading", e))?;
    if let Some(listed) = listed_files(&text)
        && let Some(extra) = entries
            .iter()
            .find(|e| e.as_str() != MARKER && !listed.contains(*e))
    {
        return Err(OutputError::new(
            dir,
            format!(
                "holds {extra}, which the cabledamp run that wrote it did not write: move it out, or give another directory (a new run replaces the whole directory)"
            ),
        ));
    }
    if !writable(target) {
        return Err(OutputError::new(
            dir,
            "cannot be replaced: it is not writable (read-only?), so its old files could not be removed",
        ));
    }
    Ok(())
}

/// Whether this process may create and remove entries in directory `dir`.
fn writable(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else {
        return false;
    };
    // SAFETY: a valid NUL-terminated path for the duration of the call.
    unsafe { libc::access(c.as_ptr(), libc::W_OK | libc::X_OK) == 0 }
}

/// Moves the finished directory `new` to `target` with one rename; an existing `target` is
/// exchanged with it atomically (Linux) and then removed. A `target` that appeared since the
/// check (a second run into the same new directory) is exchanged the same way.
fn swap_in(new: &Path, target: &Path) -> io::Result<()> {
    if fs::symlink_metadata(target).is_err() {
        match fs::rename(new, target) {
            Ok(()) => return Ok(()),
            Err(_) if target.join(MARKER).is_file() => {}
            Err(e) => return Err(e),
        }
    }
    match exchange(new, target) {
        Ok(()) => fs::remove_dir_all(new),
        Err(_) => {
            // No atomic exchange here (another OS or file system): the old directory goes
            // aside first, so the new one still arrives whole, with one rename.
            let old = temp_sibling(target);
            fs::rename(target, &old)?;
            if let Err(e) = fs::rename(new, target) {
                let _ = fs::rename(&old, target);
                return Err(e);
            }
            fs::remove_dir_all(&old)
        }
    }
}

#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        CString::new(p.as_os_str().as_bytes()).map_err(|_| io::Error::other("a NUL in the path"))
    };
    let (a, b) = (c(a)?, c(b)?);
    // SAFETY: both arguments are valid NUL-terminated paths for the duration of the call.
    let rc = unsafe {
        libc::syscall(
            libc::SYS_renameat2,
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> io::Result<()> {
    Err(io::Error::other("no atomic exchange"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_file_is_replaced_whole_and_a_link_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.csv");
        fs::write(&real, "old").unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_files(&[(&link, b"new")]).unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(&real).unwrap(), "new");
        // No temporaries left.
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().flatten().collect();
        assert_eq!(names.len(), 2);
    }

    #[test]
    fn a_device_is_written_to_not_replaced() {
        let null = Path::new("/dev/null");
        write_files(&[(null, b"x")]).unwrap();
        assert!(!fs::metadata(null).unwrap().is_file());
    }

    #[test]
    fn nothing_is_written_when_one_path_is_bad() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("c.csv");
        let bad = dir.path().join("missing/s.svg");
        let e = write_files(&[(&good, b"a"), (&bad, b"b")]).unwrap_err();
        assert!(e.to_string().contains("s.svg"), "{e}");
        assert!(!good.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        let e = write_files(&[(dir.path(), b"a")]).unwrap_err();
        assert!(e.to_string().contains("is a directory"), "{e}");
    }

    #[test]
    fn an_output_directory_is_swapped_in_whole() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("o");
        let first = OutputDir::prepare(&out).unwrap();
        first
            .write(
                &[
                    ("a.svg".into(), b"1".to_vec()),
                    ("b.json".into(), b"1".to_vec()),
                ],
                "c1",
            )
            .unwrap();
        // A second run replaces it whole: no stale a.svg.
        let second = OutputDir::prepare(&out).unwrap();
        second
            .write(&[("b.json".into(), b"2".to_vec())], "c2")
            .unwrap();
        let mut names: Vec<String> = fs::read_dir(&out)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, vec![MARKER.to_string(), "b.json".to_string()]);
        assert_eq!(fs::read_to_string(out.join("b.json")).unwrap(), "2");
        // Only the output directory is left beside it.
        assert_eq!(fs::read_dir(root.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_foreign_directory_is_refused_and_a_failed_write_leaves_nothing() {
        let root = tempfile::tempdir().unwrap();
        let foreign = root.path().join("mine");
        fs::create_dir(&foreign).unwrap();
        fs::write(foreign.join("notes.txt"), "keep").unwrap();
        let e = OutputDir::prepare(&foreign).err().expect("refused");
        assert!(e.to_string().contains("did not write"), "{e}");
        let out = root.path().join("o");
        let staged = OutputDir::prepare(&out).unwrap();
        assert!(staged.write(&[("../x".into(), vec![])], "c").is_err());
        assert!(!out.exists());
        assert_eq!(fs::read_dir(root.path()).unwrap().count(), 1);
    }
}
