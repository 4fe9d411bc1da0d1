"""The report folder of ``leafgrip validate``, written so that nothing is ever lost.

- ``--out`` may name a new path, an empty folder or an earlier leafgrip report (it holds the
  ``MARKER`` file every report gets); anything else (a folder with other files, a file, the current
  folder or one above it) is refused before anything runs, unless ``force`` (never the current
  folder or one above it: replacing it would pull the ground from under the run).
- A lock file beside the report (``.NAME.lock``, ``flock``) keeps two runs from writing the same
  report; the second is refused and told who holds it. The kernel releases the lock of a killed run.
- The report is built in ``.NAME.tmp.*`` beside it and swapped in by one atomic exchange of the two
  names (``renameat2(RENAME_EXCHANGE)``): there is never a moment without a report. Where the file
  system cannot exchange, the old report is first renamed to ``.NAME.old.*``; a run killed between
  the two renames leaves it there, and the next run puts it back before anything else.
- Leftovers of killed runs (``.NAME.tmp.*``, ``.NAME.old.*`` beside a report) are removed by the
  next run into the same folder, under its lock.
"""

from __future__ import annotations

import ctypes
import errno
import fcntl
import json
import os
import shutil
import socket
import tempfile
import time
from pathlib import Path

from ..analytic.errors import EnvironmentProblem, ParameterError
from ..analytic.outputs import probe_folder

MARKER = ".leafgrip-report"
"""The file every leafgrip report folder holds (JSON: tool, version of the layout, when it was made)."""
_AT_FDCWD = -100
_RENAME_EXCHANGE = 2


def _exchange(a: Path, b: Path) -> bool:
    """Swap the names ``a`` and ``b`` atomically (Linux renameat2); False where the system or file
    system cannot (then nothing was changed)."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV):
        return False
    raise OSError(err, os.strerror(err), str(a), None, str(b))


def is_report(path: Path) -> bool:
    """Whether ``path`` is a folder written by leafgrip validate (it holds the MARKER file)."""
    return path.is_dir() and not path.is_symlink() and (path / MARKER).is_file()


class ReportFolder:
    """The report folder ``out`` of one run: checked and locked on ``open()``, filled in ``build``
    (a temporary folder beside it), swapped in by ``commit()``; ``close()`` removes what a failed
    run built and releases the lock. Use as a context manager."""

    def __init__(self, out: str | Path, force: bool = False):
        text = str(out)
        if not text.strip():
            raise ParameterError(
                "--out",
                text,
                "a folder path (an empty value, e.g. an unset shell variable, would mean the current folder)",
            )
        self.out = Path(os.path.abspath(text))
        self.force = bool(force)
        self.build: Path | None = None
        self._lock_fd: int | None = None
        self._lock_path = self.out.parent / f".{self.out.name}.lock"

    # -- checks before anything runs ------------------------------------------------------------
    def check(self) -> None:
        """Refuse an ``out`` that a report may not replace (ParameterError), or a folder that cannot
        be written (EnvironmentProblem)."""
        out, cwd = self.out, Path(os.getcwd()).resolve()
        real = out.resolve()
        if real == cwd or real in cwd.parents or out.name in ("", ".", ".."):
            raise ParameterError(
                "--out",
                str(out),
                "a folder that is not the current folder or one above it (the report replaces the folder whole)",
            )
        if out.is_symlink():
            if not self.force:
                raise ParameterError(
                    "--out", str(out), "not a symbolic link (--force replaces the link, not what it points to)"
                )
        elif out.is_dir():
            if not is_report(out) and any(out.iterdir()) and not self.force:
                raise ParameterError(
                    "--out",
                    str(out),
                    f"a new path, an empty folder or an earlier leafgrip "
                    f"report (it holds {MARKER}): this folder holds other files; choose another "
                    "--out, or --force to replace it whole",
                )
        elif out.exists():
            if not self.force:
                raise ParameterError("--out", str(out), "a folder path, not an existing file (--force replaces it)")
        parent = out.parent
        if parent.exists() and not parent.is_dir():
            raise ParameterError("--out", str(out), f"inside a folder ({str(parent)!r} is a file)")
        try:
            parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise EnvironmentProblem(
                f"--out {str(out)!r}", f"cannot create its folder ({err.strerror or err})", "choose a writable folder"
            ) from None
        probe_folder(parent, "--out")

    # -- the lock -------------------------------------------------------------------------------
    def _acquire(self) -> None:
        while True:
            fd = os.open(self._lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = self._holder(fd)
                os.close(fd)
                raise EnvironmentProblem(
                    f"--out {str(self.out)!r}",
                    f"another leafgrip validate is writing this report ({holder})",
                    "wait for it to finish, or choose another --out",
                ) from None
            # the lock is ours only if the file we locked is still the one at the path (a run that
            # finished may have removed it between our open and our lock)
            try:
                same = os.stat(self._lock_path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        info = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        os.ftruncate(fd, 0)
        os.write(fd, json.dumps(info).encode())
        self._lock_fd = fd

    @staticmethod
    def _holder(fd: int) -> str:
        try:
            info = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
            return f"pid {info['pid']} on {info['host']}, started {info['started']}"
        except (ValueError, KeyError, OSError):
            return "a process that has not yet said who it is"

    def _release(self) -> None:
        if self._lock_fd is None:
            return
        try:
            os.unlink(self._lock_path)
        except FileNotFoundError:
            pass
        os.close(self._lock_fd)
        self._lock_fd = None

    # -- leftovers ------------------------------------------------------------------------------
    def _leftovers(self, kind: str) -> list[Path]:
        prefix = f".{self.out.name}.{kind}."
        return sorted(
            (p for p in self.out.parent.iterdir() if p.name.startswith(prefix)), key=lambda p: p.stat().st_mtime
        )

    def _recover(self) -> list[str]:
        """Under the lock: put back an old report a killed run left renamed, remove the rest."""
        done = []
        olds = self._leftovers("old")
        if olds and not self.out.exists() and not self.out.is_symlink():
            os.rename(olds[-1], self.out)
            done.append(f"restored the report a killed run had moved to {olds[-1].name}")
            olds = olds[:-1]
        for p in olds + self._leftovers("tmp"):
            _remove(p)
            done.append(f"removed {p.name}, left by a killed run")
        return done

    # -- the run ----------------------------------------------------------------------------------
    def open(self) -> list[str]:
        """Check, lock, clean up after killed runs and make the build folder; what was cleaned up."""
        self.check()
        self._acquire()
        try:
            done = self._recover()
            self.check()  # a restored report is checked like any other
            self.build = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.tmp.", dir=self.out.parent))
        except BaseException:
            self._release()
            raise
        return done

    def commit(self) -> None:
        """Swap the finished build folder in for ``out`` (atomically where the file system can)."""
        build, out = self.build, self.out
        (build / MARKER).write_text(
            json.dumps({"tool": "leafgrip validate", "layout": 1, "written": time.strftime("%Y-%m-%d %H:%M:%S")}) + "\n"
        )
        os.chmod(build, 0o755)
        if out.exists() or out.is_symlink():
            if _exchange(build, out):
                self.build = build  # now holds the old report, removed by close()
                return
            old = out.parent / f".{out.name}.old.{os.getpid()}"
            os.rename(out, old)
            os.rename(build, out)
            self.build = None
            _remove(old)
            return
        os.rename(build, out)
        self.build = None

    def close(self) -> None:
        if self.build is not None:
            _remove(self.build)
            self.build = None
        self._release()

    def __enter__(self) -> "ReportFolder":
        self.open()
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)
