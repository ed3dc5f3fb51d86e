"""Atomic output: a report is either completely written or not touched at all.

Every single file is written to a temporary file in the target's own directory and renamed into place
(``os.replace`` is atomic on POSIX). :class:`OutputDir` publishes a whole report as one set: it is
written into a hidden directory beside the target, and that directory is swapped in for the target in
one step (docs/decisions.md, "Publishing a report"), so that a reader, a crash or a kill never sees half
an old and half a new report. Two runs into one target are not serialised but refused: the second
exits with code 2 at once (a lock file beside the target, held for the run).
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from ..errors import InputError, WheelmaintError

__all__ = ["atomic_write_text", "atomic_write_bytes", "OutputDir", "exchange_directories"]


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


STAGING_INFIX = ".wheelmaint-staging-"
PREVIOUS_INFIX = ".wheelmaint-previous"
LOCK_INFIX = ".wheelmaint-lock"
#: renameat2's flag that swaps two existing paths atomically (Linux 3.15+, glibc 2.28+).
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _libc_renameat2():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        function = libc.renameat2
    except (OSError, AttributeError):
        return None
    function.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    function.restype = ctypes.c_int
    return function


_renameat2 = _libc_renameat2()


def exchange_directories(a: Path, b: Path) -> bool:
    """Swap two existing directories in one atomic step (Linux ``renameat2(RENAME_EXCHANGE)``).

    Returns False where the system cannot do it (another OS, an old kernel or C library, a file
    system without the operation); then nothing has changed.
    """
    if _renameat2 is None:
        return False
    if _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(code, os.strerror(code), str(b))


def _fsync_directory(path: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _is_report(folder: Path) -> bool:
    """An empty folder, or one holding a wheelmaint manifest.json: a folder a report may replace."""
    try:
        entries = list(folder.iterdir())
    except OSError:
        return False
    if not entries:
        return True
    try:
        manifest = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(manifest, dict) and "wheelmaint_version" in manifest


class _Lock:
    """An exclusive, non-blocking lock on a file beside the target, removed when released.

    The file is removed by its holder while it still holds the lock; a run that locked a file just
    removed sees that its path now names another file (or none) and tries again.
    """

    def __init__(self, path: Path):
        self.path = path
        self.fd: int | None = None

    def acquire(self, target: Path) -> None:
        import fcntl

        for _ in range(100):
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                raise InputError(
                    f"{target}: another wheelmaint run is writing this report; wait for it to finish or give "
                    "another --out"
                ) from None
            try:
                same = os.stat(self.path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.write(fd, f"{os.getpid()}\n".encode())
                self.fd = fd
                return
            os.close(fd)  # locked a file its holder had just removed: lock the new one
        raise InputError(f"{target}: cannot lock the report for writing")

    def release(self) -> None:
        if self.fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)
        os.close(self.fd)
        self.fd = None


class OutputDir:
    """Stage a report's files and publish them together, as one set.

    >>> with OutputDir("out") as out:          # doctest: +SKIP
    ...     out.write_text("risk.csv", text)
    ...     fig.savefig(out.path("life.png"))

    Entering locks the target (a second run into it exits with code 2) and creates the hidden
    staging directory ``.NAME.wheelmaint-staging-*`` beside it. Leaving the block without an
    exception swaps the staged directory in for the target in one step; on any exception, Ctrl-C
    and SIGTERM included, the staging directory is removed and the previous report is left as it
    was. So everything that can fail (printing to stdout, encoding) belongs inside the block.
    A run killed outright leaves only its staging directory and lock file, which the next run
    removes. The target is the report's own folder and is replaced as a whole: a folder that is
    not empty and is not a wheelmaint report (no manifest.json) is refused.
    """

    def __init__(self, target: str | Path):
        self.target = Path(target)
        if self.target.exists() and not self.target.is_dir():
            raise InputError(f"{self.target}: --out must be a directory, found a file")
        self._staging: Path | None = None
        self._lock: _Lock | None = None
        self.written: list[Path] = []
        self._syncer: Any = None  # a thread that puts each file written here on disk while the run goes on
        self._syncing: dict[str, Any] = {}  # name -> the future of its fsync

    @property
    def _final(self) -> Path:
        """The directory that is replaced: the target's real path (a symbolic link to it is kept)."""
        return Path(os.path.realpath(self.target))

    def _sibling(self, infix: str) -> Path:
        final = self._final
        return final.parent / f".{final.name}{infix}"

    def __enter__(self) -> OutputDir:
        final = self._final
        if final == Path(final.anchor) or Path.cwd().resolve().is_relative_to(final):
            raise InputError(f"{self.target}: --out would replace the current directory or one above it")
        try:
            final.parent.mkdir(parents=True, exist_ok=True)
            lock = _Lock(self._sibling(LOCK_INFIX))
            lock.acquire(self.target)
        except OSError as exc:
            raise InputError(f"{self.target}: cannot create output directory: {exc.strerror or exc}") from None
        try:
            self._recover(final)
            if final.exists() and not final.is_dir():
                raise InputError(f"{self.target}: --out must be a directory, found a file")
            if final.is_dir() and not _is_report(final):
                raise InputError(
                    f"{self.target}: --out is a folder that is not a wheelmaint report (it is not empty and has "
                    "no manifest.json); a report replaces its folder as a whole, so give a new or empty folder"
                )
            self._staging = Path(tempfile.mkdtemp(prefix=f".{final.name}{STAGING_INFIX}", dir=final.parent))
        except OSError as exc:
            lock.release()
            raise InputError(f"{self.target}: cannot create output directory: {exc.strerror or exc}") from None
        except BaseException:
            lock.release()
            raise
        self._lock = lock
        return self

    def _recover(self, final: Path) -> None:
        """Under the lock: remove what killed runs left beside the target, and put back a previous
        report that a killed fallback swap (below) had moved aside."""
        previous = self._sibling(PREVIOUS_INFIX)
        if previous.is_dir():
            if final.exists():
                shutil.rmtree(previous, ignore_errors=True)
            else:
                os.rename(previous, final)
        for stale in final.parent.glob(f".{final.name}{STAGING_INFIX}*"):
            shutil.rmtree(stale, ignore_errors=True)

    def path(self, name: str) -> Path:
        """Staging path for a file of the report (``name`` may not leave the report directory)."""
        if self._staging is None:
            raise RuntimeError("OutputDir used outside its 'with' block")
        relative = Path(name)
        if relative.is_absolute() or ".." in relative.parts:
            raise ValueError(f"output name must stay inside the report directory: {name}")
        full = self._staging / relative
        full.parent.mkdir(parents=True, exist_ok=True)
        return full

    def write_text(self, name: str, text: str) -> Path:
        target = self.path(name)
        target.write_text(text, encoding="utf-8")
        self._sync_soon(name, target)
        return target

    def write_bytes(self, name: str, data: bytes) -> Path:
        target = self.path(name)
        target.write_bytes(data)
        self._sync_soon(name, target)
        return target

    def _sync_soon(self, name: str, target: Path) -> None:
        """Put the file on disk in a background thread (fsync waits for the disk, not for the interpreter
        lock), so that publishing need not wait for it: at 100,000 wheelsets the report is about 220 MB."""
        if self._syncer is None:
            from concurrent.futures import ThreadPoolExecutor

            self._syncer = ThreadPoolExecutor(max_workers=1, thread_name_prefix="wheelmaint-fsync")
        self._syncing[str(Path(name))] = self._syncer.submit(_fsync_file, target)

    def _stop_syncing(self) -> None:
        if self._syncer is not None:
            self._syncer.shutdown(wait=True, cancel_futures=True)
            self._syncer = None

    def staged_names(self) -> list[str]:
        """The report's files written so far, relative to the report directory (sorted)."""
        assert self._staging is not None
        return sorted(str(p.relative_to(self._staging)) for p in self._staging.rglob("*") if p.is_file())

    def _publish(self) -> None:
        from .._stages import stage

        with stage("publish"):
            self._publish_staged()

    def _publish_staged(self) -> None:
        assert self._staging is not None
        final = self._final
        names = self.staged_names()
        for name in names:  # on disk before they are published (most already are, by the syncing thread)
            syncing = self._syncing.pop(name, None)
            if syncing is not None:
                syncing.result()
            else:
                _fsync_file(self._staging / name)
        self._stop_syncing()
        os.chmod(self._staging, 0o777 & ~_umask())  # mkdtemp makes it 0700; a report folder is not private
        if not final.exists():
            os.rename(self._staging, final)
        elif not exchange_directories(self._staging, final):
            # no atomic exchange here: the previous report is moved aside first; a run killed between the
            # two renames leaves it as .NAME.wheelmaint-previous, which the next run puts back
            previous = self._sibling(PREVIOUS_INFIX)
            os.rename(final, previous)
            os.rename(self._staging, final)
            os.rename(previous, self._staging)  # removed with the staging directory below
        _fsync_directory(final.parent)
        self.written = [self.target / name for name in names]

    def __exit__(self, exc_type, exc, tb) -> None:
        assert self._staging is not None and self._lock is not None
        try:
            if exc_type is None:
                try:
                    self._publish()
                except OSError as exc_publish:
                    raise WheelmaintError(
                        f"{self.target}: cannot publish the report: {exc_publish.strerror or exc_publish}"
                    ) from None
        finally:
            self._stop_syncing()
            shutil.rmtree(self._staging, ignore_errors=True)  # after a swap: the previous report
            self._lock.release()


def _fsync_file(path: Path) -> None:
    """Wait until the file's data is on disk."""
    with open(path, "rb") as handle:
        os.fsync(handle.fileno())


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
