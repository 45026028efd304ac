"""The sandbox a student's kernel runs in while it is graded: bubblewrap namespaces and an unprivileged user.

What the kernel sees (mount namespace): the system's /usr, /etc and friends read-only, the Python installation
and the course's virtualenv read-only, a copy of `robodyn` and `course` read-only (`KernelEnv`), its working
folder holding only that submission (writable, as HOME) and the folder of its connection sockets. Not the
course root, not the gradebook, not other submissions. No network (its own network namespace: the kernel talks
to the grader over Unix sockets), its own PID namespace (every process it starts ends with it), memory and file
limits. As root (CI, a grading server) the kernel runs as `nobody` (setpriv); as another user, in an
unprivileged user namespace.

    mode()            "root", "userns" or None (no sandbox possible here; see course/README.md)
    wrap(argv, ...)   the command that runs argv inside the sandbox

COURSE_SANDBOX=off turns it off (for debugging; every grade is then marked for review), =require makes a
missing sandbox an error.
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SANDBOX_UID = 65534  # nobody
HOME = "/home/student"
MEMORY_BYTES = 4 * 2**30
MAX_PROCESSES = 512
MAX_FILE_BYTES = 256 * 2**20


def _bwrap() -> str | None:
    return shutil.which("bwrap")


def _ro_system() -> list[str]:
    args = []
    for top in ("/usr", "/etc", "/opt"):
        if os.path.isdir(top):
            args += ["--ro-bind", top, top]
    for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    return args


def _parents(path: str, made: set[str]) -> list[str]:
    out = []
    parts = Path(path).parts
    for k in range(2, len(parts)):
        p = str(Path(*parts[:k]))
        if p not in made and not p.startswith(("/usr", "/etc", "/opt")):
            made.add(p)
            out += ["--perms", "0755", "--dir", p]
    return out


def _python_trees() -> list[str]:
    trees = []
    for p in {
        sys.prefix,
        sys.base_prefix,
        os.path.dirname(os.path.dirname(os.path.realpath(sys.executable))),
    }:
        if p and not p.startswith(("/usr/", "/etc/", "/opt/")) and p not in ("/usr", "/"):
            trees.append(p)
    return sorted(set(trees))


def _base_args(workdir: Path, rundir: Path, env_dir: Path) -> list[str]:
    args = [
        _bwrap() or "bwrap",
        "--unshare-ipc",
        "--unshare-pid",
        "--unshare-net",
        "--unshare-uts",
        "--unshare-cgroup-try",
        "--die-with-parent",
        "--new-session",
        "--hostname",
        "sandbox",
    ]
    args += _ro_system()
    args += ["--proc", "/proc", "--dev", "/dev", "--tmpfs", "/tmp", "--perms", "0755", "--dir", "/home"]
    made: set[str] = set()
    for tree in _python_trees():
        args += _parents(tree, made) + ["--ro-bind", tree, tree]
    args += _parents(str(env_dir), made) + ["--ro-bind", str(env_dir), str(env_dir)]
    args += _parents(str(rundir), made) + ["--bind", str(rundir), str(rundir)]
    args += ["--bind", str(workdir), HOME, "--chdir", HOME]
    return args


@functools.lru_cache(maxsize=1)
def _probe() -> str | None:
    if _bwrap() is None or not sys.platform.startswith("linux"):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        work, run, env_dir = (Path(tmp) / n for n in ("w", "r", "e"))
        for d in (work, run, env_dir):
            d.mkdir()
            d.chmod(0o777)
        candidates = ["root"] if os.geteuid() == 0 else []
        candidates.append("userns")
        for m in candidates:
            cmd = _wrap_mode(m, [sys.executable, "-c", "import os; print(os.getuid())"], work, run, env_dir)
            try:
                proc = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
            except (OSError, subprocess.TimeoutExpired):
                continue
            if proc.returncode == 0 and proc.stdout.strip():
                return m
    return None


def mode(environ=None) -> str | None:
    """How kernels are sandboxed here: "root", "userns", or None; COURSE_SANDBOX from `environ` (default
    os.environ) can turn it off or require it."""
    setting = (os.environ if environ is None else environ).get("COURSE_SANDBOX", "").strip().lower()
    if setting in ("off", "0", "no", "false"):
        return None
    found = _probe()
    if found is None and setting == "require":
        raise RuntimeError(
            "COURSE_SANDBOX=require, but no sandbox can be made here: install bubblewrap (apt-get install "
            "bubblewrap) and run as root or with unprivileged user namespaces enabled"
        )
    return found


def _wrap_mode(m: str, argv: list[str], workdir: Path, rundir: Path, env_dir: Path, env: dict | None = None):
    args = _base_args(workdir, rundir, env_dir) + ["--clearenv"]
    for k, v in (env or {}).items():
        args += ["--setenv", k, v]
    limits = ["prlimit", f"--as={MEMORY_BYTES}", f"--fsize={MAX_FILE_BYTES}", "--core=0"]
    if m == "root":
        args += ["--"] + limits + [f"--nproc={MAX_PROCESSES}", "--"]
        args += [
            "setpriv",
            f"--reuid={SANDBOX_UID}",
            f"--regid={SANDBOX_UID}",
            "--clear-groups",
            "--no-new-privs",
            "--",
        ]
    else:
        args = args[:1] + ["--unshare-user", "--cap-drop", "ALL"] + args[1:]
        args += ["--"] + limits + ["--"]
    return args + list(argv)


def wrap(
    argv: list[str], workdir: Path, rundir: Path, env_dir: Path, env: dict, m: str | None = None
) -> list[str]:
    """argv run in the sandbox (mode m, default `mode()`), with exactly `env` as its environment."""
    m = m or mode()
    if m is None:
        raise RuntimeError("no sandbox available")
    return _wrap_mode(m, argv, workdir, rundir, env_dir, env)


def prepare_folder(path: Path, m: str | None) -> None:
    """Make a folder the sandboxed kernel can write: owned by the sandbox user when running as root."""
    path.mkdir(parents=True, exist_ok=True)
    if m == "root":
        for p in [path, *path.rglob("*")]:
            os.chown(p, SANDBOX_UID, SANDBOX_UID, follow_symlinks=False)
    path.chmod(0o700 if m == "root" else 0o755)


class KernelEnv:
    """A read-only copy of the course's own packages for kernels, and a prebuilt matplotlib font cache.

    The editable install points into the course root, which a sandbox cannot see; this copy is what its
    `import robodyn` and `from course import checks` find (PYTHONPATH comes before site-packages). It is built
    once per version of the packages, in the grader's cache folder (COURSE_CACHE, default ~/.cache/robodyn-course),
    which only the grader can write; `temporary=True` builds a private one that `close` removes.
    """

    def __init__(self, temporary: bool = False):
        import hashlib

        import course
        import robodyn

        self._sources = [Path(pkg.__file__).resolve().parent for pkg in (robodyn, course)]
        digest = hashlib.sha256(sys.executable.encode())
        for src in self._sources:
            for f in sorted(src.rglob("*.py")):
                digest.update(str(f.relative_to(src.parent)).encode() + f.read_bytes())
        self.temporary = temporary
        cache = Path(os.environ.get("COURSE_CACHE") or Path.home() / ".cache" / "robodyn-course")
        self.dir = cache / f"kernel-env-{digest.hexdigest()[:16]}"
        if temporary or not self._usable(cache):
            self.temporary = True
            self.dir = Path(tempfile.mkdtemp(prefix="course-kernel-env-"))
            self._build(self.dir)
        elif not (self.dir / "ready").exists():
            scratch = Path(tempfile.mkdtemp(prefix=".building-", dir=cache))
            self._build(scratch)
            (scratch / "ready").touch()
            try:
                scratch.rename(self.dir)
            except OSError:  # another grader built it first
                shutil.rmtree(scratch, ignore_errors=True)
        self.mpl = self.dir / "mpl"

    @staticmethod
    def _usable(cache: Path) -> bool:
        try:
            cache.mkdir(parents=True, exist_ok=True)
            return os.access(cache, os.W_OK)
        except OSError:
            return False

    def _build(self, where: Path) -> None:
        site = where / "site"
        for src in self._sources:
            shutil.copytree(src, site / src.name, ignore=shutil.ignore_patterns("__pycache__", "*.md"))
        (where / "mpl").mkdir()
        subprocess.run(
            [sys.executable, "-c", "import matplotlib.font_manager"],
            env={**os.environ, "MPLCONFIGDIR": str(where / "mpl")},
            capture_output=True,
            timeout=120,
        )
        for p in [where, *where.rglob("*")]:
            p.chmod(0o755 if p.is_dir() else 0o644)

    @property
    def site(self) -> Path:
        return self.dir / "site"

    def seed_home(self, home: Path) -> None:
        """Copy the font cache into a kernel's home, so matplotlib does not rebuild it for every student."""
        target = home / ".config" / "matplotlib"
        shutil.copytree(self.mpl, target, dirs_exist_ok=True)

    def close(self) -> None:
        if self.temporary:
            shutil.rmtree(self.dir, ignore_errors=True)
