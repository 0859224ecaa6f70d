//! Ctrl-C and SIGTERM leave no output file and no temporary file behind.
//!
//! Outputs are written to temporary files ([`stage`]) registered here, and renamed into place
//! together by [`commit`]. A signal (caught on a thread of its own, `signal-hook`) takes the
//! same lock as a commit, removes every registered temporary file, runs the hook a batch left
//! (which writes its summary: the files already committed stay, the summary says which were
//! not done), and exits with 130 (SIGINT) or 143 (SIGTERM). Since a temporary file is created
//! and a commit renames under that lock, a signal comes either before a commit (nothing of it
//! is in place) or after it (all of it is), never half way.
//!
//! A target that is not a regular file (`/dev/null`, `/dev/stdout` on a pipe or terminal, a
//! FIFO) is never renamed over: its output is staged in the system's temporary folder and
//! copied into it at the commit. A symbolic link to a file is followed, and the file it names
//! is replaced (the link stays).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use bristle::error::{BristleError, Result};

/// What a signal cleans up.
struct State {
    /// Temporary files written but not yet renamed into place.
    temps: Vec<PathBuf>,
    /// Run once on a signal, before exiting (a batch writes its summary).
    hook: Option<Box<dyn FnOnce() + Send>>,
}

static STATE: Mutex<State> = Mutex::new(State { temps: Vec::new(), hook: None });

fn lock() -> MutexGuard<'static, State> {
    // A thread that panicked while holding the lock left the list itself intact.
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Catches SIGINT and SIGTERM for the rest of the process.
pub fn install() -> Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
        .map_err(|e| BristleError::internal(format!("cannot catch signals: {e}")))?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until the process exits: no file is created or renamed after this.
                let mut state = lock();
                for tmp in state.temps.drain(..) {
                    let _ = std::fs::remove_file(tmp);
                }
                if let Some(hook) = state.hook.take() {
                    hook();
                }
                let name = if signal == SIGINT { "SIGINT" } else { "SIGTERM" };
                eprintln!("bristle: interrupted ({name}): no partial output was left");
                std::process::exit(128 + signal);
            }
        })
        .map_err(|e| BristleError::internal(format!("cannot catch signals: {e}")))?;
    Ok(())
}

/// Sets the hook a signal runs before exiting (replacing any earlier one). It runs with the
/// lock held: it must not stage or commit files itself (use [`write_unregistered`]).
pub fn set_hook(hook: Box<dyn FnOnce() + Send>) {
    lock().hook = Some(hook);
}

/// An output written to a temporary file beside its target, not yet in place. Dropped
/// uncommitted (an error later in the run), its temporary file is removed.
pub struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    /// The target is a device, pipe or FIFO: copied into, not renamed over.
    copy_into: bool,
    committed: bool,
}

/// Where an output to `path` goes: the file to put in place (a symbolic link's file), and
/// whether it is something other than a regular file, to write into instead of replacing.
fn placement(path: &Path) -> (PathBuf, bool) {
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() && !meta.is_dir() => (path.to_path_buf(), true),
        Ok(_) if path.is_symlink() => {
            (std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()), false)
        }
        _ => (path.to_path_buf(), false),
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            lock().temps.retain(|t| t != &self.tmp);
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// The temporary file `.NAME.PID.N.tmp` beside `target` (in the system's temporary folder
/// for a target that is copied into).
fn temp_path(target: &Path, copy_into: bool) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = match target.parent() {
        _ if copy_into => std::env::temp_dir(),
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

fn write_fail(path: &Path, e: std::io::Error) -> BristleError {
    BristleError::internal(format!("cannot write: {e}")).in_file(path.to_string_lossy())
}

/// Writes `bytes` to a registered temporary file beside `path`, synced to disk.
pub fn stage(path: &str, bytes: &[u8]) -> Result<Staged> {
    stage_with(path, |out| out.write_all(bytes))
}

/// A registered temporary file beside `path`, created under the lock, so that a signal
/// either sees it registered or finds it not yet made.
fn create_registered(target: &Path, copy_into: bool) -> Result<(PathBuf, std::fs::File)> {
    let tmp = temp_path(target, copy_into);
    let mut state = lock();
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(true)
        .open(&tmp)
        .map_err(|e| write_fail(target, e))?;
    state.temps.push(tmp.clone());
    Ok((tmp, file))
}

/// [`stage`] of what `write` writes (through a buffer), synced to disk.
pub fn stage_with(
    path: &str,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<Staged> {
    let (target, copy_into) = placement(Path::new(path));
    let (tmp, file) = create_registered(&target, copy_into)?;
    let staged = Staged { tmp, target, copy_into, committed: false };
    let mut out = std::io::BufWriter::new(file);
    write(&mut out)
        .and_then(|_| out.into_inner().map_err(|e| e.into_error()))
        .and_then(|file| file.sync_all())
        .map_err(|e| write_fail(&staged.target, e))?;
    Ok(staged)
}

/// A temporary file beside an output for the run's own use, never put in place: removed when
/// dropped, or by a signal like any staged file.
pub struct Scratch {
    tmp: PathBuf,
    pub file: std::fs::File,
}

impl Drop for Scratch {
    fn drop(&mut self) {
        lock().temps.retain(|t| t != &self.tmp);
        let _ = std::fs::remove_file(&self.tmp);
    }
}

/// A [`Scratch`] file beside `path`, open for reading and writing.
pub fn scratch(path: &str) -> Result<Scratch> {
    let (target, copy_into) = placement(Path::new(path));
    let (tmp, file) = create_registered(&target, copy_into)?;
    Ok(Scratch { tmp, file })
}

/// Renames every staged file into place and then runs `then`, all under the lock, so that a
/// signal sees all of it done or none. On an error the files not yet renamed are removed.
pub fn commit(staged: Vec<Staged>, then: impl FnOnce()) -> Result<()> {
    commit_with(staged, |_| then())
}

/// Commits the last outputs of a run and drops the hook with them: from here on a signal
/// finds nothing left to do.
pub fn commit_final(staged: Vec<Staged>) -> Result<()> {
    let mut hook = None;
    let result = commit_with(staged, |state| hook = state.hook.take());
    // Dropped outside the lock: the hook may own things whose drop takes time.
    drop(hook);
    result
}

fn commit_with(staged: Vec<Staged>, then: impl FnOnce(&mut State)) -> Result<()> {
    let mut state = lock();
    let mut result = Ok(());
    for mut s in staged {
        if result.is_ok() {
            result =
                put_in_place(&s.tmp, &s.target, s.copy_into).map_err(|e| write_fail(&s.target, e));
        }
        if result.is_err() {
            let _ = std::fs::remove_file(&s.tmp);
        }
        state.temps.retain(|t| t != &s.tmp);
        s.committed = true;
    }
    if result.is_ok() {
        then(&mut state);
    }
    result
}

/// Renames `tmp` over `target`, or copies it into a target that is not a regular file (the
/// temporary file is then removed).
fn put_in_place(tmp: &Path, target: &Path, copy_into: bool) -> std::io::Result<()> {
    if !copy_into {
        return std::fs::rename(tmp, target);
    }
    let copied = std::fs::File::open(tmp).and_then(|mut from| {
        let mut into = std::fs::OpenOptions::new().write(true).open(target)?;
        std::io::copy(&mut from, &mut into)?;
        into.flush()
    });
    let _ = std::fs::remove_file(tmp);
    copied
}

/// Writes `bytes` to `path` through a temporary file and a rename, outside the registry: for
/// a hook, which runs with the lock held.
pub fn write_unregistered(path: &str, bytes: &[u8]) -> Result<()> {
    let (target, copy_into) = placement(Path::new(path));
    let tmp = temp_path(&target, copy_into);
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| put_in_place(&tmp, &target, copy_into));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(write_fail(&target, e));
    }
    Ok(())
}
