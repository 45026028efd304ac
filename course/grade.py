"""`python -m course grade`: collect, autograde, feedback, grades CSV, and a table of students x assignments.

    report = grade(root, ["04_mass_matrix"], collect_from="downloads/")   # or a .zip, or "exchange"
    print(report.table())

Steps, for each assignment (a problem with one submission never stops the others):
1. gradebook: nbgrader's GenerateAssignment records the source cells (with hidden tests) and the due date from
   the outline; its student copy goes to a temporary folder, so release/ is never rewritten here;
2. collect into submitted/<student>/<assignment>/ from a folder, an LMS zip, or nbgrader's exchange;
3. repair what would make nbgrader skip or abort (a renamed notebook, a wrong nbgrader schema version, broken
   cell metadata), keeping the original under grading/originals/; scan answer cells for tampering;
4. `nbgrader autograde` (one process for the batch; a cell that runs too long is interrupted by nbgrader);
5. a submission whose kernel died (os._exit, a crash) is run again cell by cell to find the cell that
   killed it; that cell is replaced by an error and the submission is graded again, flagged for review;
6. `nbgrader generate_feedback` (hidden tests and their tracebacks stripped, see course/nbgrader_ext.py),
   checked for hidden-test text, and released through the exchange when the submissions came from there;
7. `nbgrader export` to grading/grades.csv.

`demo()` does all of this in a temporary course for sample students made from the course itself: the solution
and the blank release (what `make grade` runs with no arguments).
"""

from __future__ import annotations

import copy
import datetime as dt
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from . import build as bld
from . import notebooks as nbu
from . import tamper
from .outline import OUTLINE, Outline

GRADING_DIR = "grading"  # our own outputs under the course root (git-ignored): originals, grades.csv
DEFAULT_NAME_PATTERN = r"^(?P<student>[^/_]+)[/_]"  # "alice/x.ipynb" or "alice_123_x.ipynb" (Moodle, Canvas)
_STUDENT_OK = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
KILLED_NOTE = "This cell stopped the Python kernel while the notebook was graded, so the grader skipped it."


@dataclass
class Result:
    student: str
    assignment: str
    status: str = "graded"  # graded | salvaged | failed
    score: float | None = None
    max_score: float = 0.0
    late_penalty: float = 0.0
    needs_manual: bool = False
    notes: list[str] = field(default_factory=list)
    findings: list[tamper.Finding] = field(default_factory=list)

    @property
    def marks(self) -> str:
        m = ""
        if self.status == "salvaged":
            m += "!"
        if self.status == "failed":
            m += "X"
        if self.findings:
            m += "?"
        if self.late_penalty:
            m += "L"
        if self.needs_manual:
            m += "m"
        return m


@dataclass
class Report:
    root: Path
    assignments: list[str]
    results: dict[tuple[str, str], Result] = field(default_factory=dict)
    csv: Path | None = None
    problems: list[str] = field(default_factory=list)

    def result(self, student: str, assignment: str) -> Result:
        return self.results[(student, assignment)]

    @property
    def students(self) -> list[str]:
        return sorted({s for s, _ in self.results})

    @property
    def ok(self) -> bool:
        """True when every collected submission got a grade (flags for review do not count against it)."""
        return not self.problems and all(r.status != "failed" for r in self.results.values())

    def table(self) -> str:
        if not self.results:
            return "no submissions"
        head = ["student"] + self.assignments + ["total"]
        rows = []
        for s in self.students:
            row, total, top = [s], 0.0, 0.0
            for a in self.assignments:
                r = self.results.get((s, a))
                if r is None:
                    row.append("-")
                    continue
                score = "?" if r.score is None else f"{r.score:g}"
                row.append(f"{score}/{r.max_score:g}{r.marks}")
                total += r.score or 0.0
                top += r.max_score
            row.append(f"{total:g}/{top:g}")
            rows.append(row)
        widths = [max(len(str(x)) for x in col) for col in zip(head, *rows, strict=True)]
        fmt = "  ".join(f"{{:{'<' if i == 0 else '>'}{w}}}" for i, w in enumerate(widths))
        lines = [fmt.format(*head), fmt.format(*("-" * w for w in widths))] + [fmt.format(*r) for r in rows]
        lines.append(
            "marks: ! kernel died, graded without the cell that killed it; X could not be graded; "
            "? review for tampering; L late penalty applied; m needs manual grading"
        )
        details = []
        for (s, a), r in sorted(self.results.items()):
            for note in r.notes:
                details.append(f"  {s} / {a}: {note}")
            for f in r.findings:
                details.append(f"  {s} / {a}: tamper? {f}")
        if details:
            lines += ["", "details:"] + details
        for p in self.problems:
            lines.append(f"problem: {p}")
        return "\n".join(lines)


# ------------------------------------------------------------------------------------------------------------
# Running nbgrader


def nbgrader(
    root: Path, *args: str, env: dict | None = None, timeout: float | None = None
) -> subprocess.CompletedProcess:
    """One nbgrader command in `root`, with this interpreter's bin/ first on PATH (nbgrader runs alembic)."""
    full_env = os.environ.copy()
    full_env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + full_env.get("PATH", "")
    full_env.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "nbgrader", *args],
        cwd=root,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def gradebook(root: Path):
    """nbgrader's Gradebook of a course root. Opening one runs `alembic`, found on PATH: put this
    interpreter's
    bin/ there first, as for the nbgrader commands."""
    from nbgrader.api import Gradebook

    bin_dir = str(Path(sys.executable).parent)
    if bin_dir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")
    return Gradebook(f"sqlite:///{Path(root) / 'gradebook.db'}")


def ensure_config(root: Path) -> None:
    """A course root needs nbgrader_config.py; temporary courses get a copy of the repository's."""
    target = root / bld.CONFIG_NAME
    if not target.exists():
        shutil.copy2(bld.REPO_ROOT / bld.CONFIG_NAME, target)


def prepare_gradebook(root: Path, ids: list[str], outline: Outline) -> None:
    """Record each assignment's source cells (with hidden tests) and due date in root/gradebook.db."""
    from nbgrader.converters import GenerateAssignment
    from nbgrader.coursedir import CourseDirectory
    from nbgrader.utils import capture_log

    ensure_config(root)
    gradebook(root).close()  # puts bin/ on PATH before nbgrader opens the database itself
    with tempfile.TemporaryDirectory(prefix="course-gradebook-") as scratch:
        cfg = bld.load_config(root, CourseDirectory={"root": str(root), "release_directory": scratch})
        for aid in ids:
            coursedir = CourseDirectory(config=cfg)
            coursedir.assignment_id = aid
            app = GenerateAssignment(coursedir=coursedir, config=cfg)
            app.force = True
            app.create_assignment = True
            result = capture_log(app)
            if not result["success"]:
                raise RuntimeError(
                    f"nbgrader could not record {aid} in the gradebook:\n{result.get('log', '')}"
                    f"\n{result.get('error', '')}"
                )
    with gradebook(root) as gb:
        for aid in ids:
            due = outline[aid].due.astimezone(dt.timezone.utc).replace(tzinfo=None)
            gb.update_or_create_assignment(aid, duedate=due)


# ------------------------------------------------------------------------------------------------------------
# Collecting


def _student_id(raw: str) -> str:
    sid = re.sub(r"[^A-Za-z0-9_.-]", "_", raw.strip()).strip("._")
    return sid or "unknown"


def _place(root: Path, student: str, aid: str, files: dict[str, bytes], timestamp: str | None) -> None:
    dest = root / "submitted" / student / aid
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for name, data in files.items():
        (dest / name).write_bytes(data)
    if timestamp:
        (dest / "timestamp.txt").write_text(timestamp)


def collect_folder(root: Path, folder: Path, ids: list[str], out: Callable) -> int:
    """Copy `folder/<student>/<assignment>/*` or `folder/<student>/<assignment>.ipynb` into submitted/."""
    count = 0
    for student_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        student = _student_id(student_dir.name)
        for aid in ids:
            sub = student_dir / aid
            files: dict[str, bytes] = {}
            stamp = None
            if sub.is_dir():
                files = {
                    p.name: p.read_bytes() for p in sub.iterdir() if p.is_file() and p.name != "timestamp.txt"
                }
                if (sub / "timestamp.txt").is_file():
                    stamp = (sub / "timestamp.txt").read_text().strip()
            elif (student_dir / f"{aid}.ipynb").is_file():
                files = {f"{aid}.ipynb": (student_dir / f"{aid}.ipynb").read_bytes()}
            if files:
                _place(root, student, aid, files, stamp)
                count += 1
    out(f"collect: {count} submission(s) from {folder}")
    return count


def collect_zip(
    root: Path, archive: Path, ids: list[str], out: Callable, name_pattern: str = DEFAULT_NAME_PATTERN
) -> int:
    """Submissions from an LMS download: entries `<student>/<file>.ipynb` or `<student>_<anything>.ipynb`.

    `name_pattern` is a regular expression with a group named `student`, matched against each entry's path.
    The assignment is recognised from the notebook's name; with one assignment any notebook is taken as it.
    Each entry's time in the zip is kept as the submission time.
    """
    pattern = re.compile(name_pattern)
    found: dict[tuple[str, str], tuple[bytes, str]] = {}
    with zipfile.ZipFile(archive) as z:
        entries = [
            i
            for i in z.infolist()
            if not i.is_dir() and i.filename.endswith(".ipynb") and "__MACOSX" not in i.filename
        ]
        # Many LMS downloads wrap everything in one top folder ("Assignment 4 - submissions/..."): drop it.
        tops = {i.filename.split("/", 1)[0] for i in entries}
        strip = len(tops) == 1 and all(i.filename.count("/") >= 2 for i in entries)
        for info in entries:
            name = info.filename.split("/", 1)[1] if strip else info.filename
            m = pattern.match(name)
            if not m or "student" not in m.groupdict():
                out(f"collect: skipped {info.filename!r}: no student name in it (pattern {name_pattern!r})")
                continue
            base = Path(name).name
            aid = next((a for a in ids if a in base), ids[0] if len(ids) == 1 else None)
            if aid is None:
                out(f"collect: skipped {info.filename!r}: it names none of {', '.join(ids)}")
                continue
            stamp = dt.datetime(*info.date_time).strftime("%Y-%m-%d %H:%M:%S.%f UTC")
            found[(_student_id(m.group("student")), aid)] = (z.read(info), stamp)
    for (student, aid), (data, stamp) in sorted(found.items()):
        _place(root, student, aid, {f"{aid}.ipynb": data}, stamp)
    out(f"collect: {len(found)} submission(s) from {archive}")
    return len(found)


def collect_exchange(root: Path, ids: list[str], out: Callable, env: dict | None = None) -> list[str]:
    problems = []
    for aid in ids:
        proc = nbgrader(root, "collect", aid, "--update", env=env)
        if proc.returncode != 0:
            problems.append(f"nbgrader collect {aid} failed:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    out(f"collect: nbgrader exchange for {', '.join(ids)}")
    return problems


# ------------------------------------------------------------------------------------------------------------
# Repairs, scans, salvage


def _backup(root: Path, student: str, aid: str) -> Path:
    src = root / "submitted" / student / aid
    dest = root / GRADING_DIR / "originals" / student / aid
    if not dest.exists():
        shutil.copytree(src, dest)
    return dest


def repair(root: Path, aid: str, student: str) -> list[str]:
    """Fix what makes nbgrader skip a submission or abort the batch; notes say what changed."""
    from nbgrader.nbgraderformat import MetadataValidator

    folder = root / "submitted" / student / aid
    notes = []
    expected = folder / f"{aid}.ipynb"
    notebooks_here = sorted(folder.glob("*.ipynb"))
    if not expected.exists():
        if len(notebooks_here) == 1:
            _backup(root, student, aid)
            notebooks_here[0].rename(expected)
            notes.append(f"the notebook was named {notebooks_here[0].name!r}; graded as {expected.name}")
        elif not notebooks_here:
            notes.append(f"no notebook in the submission (expected {expected.name})")
            return notes
        else:
            notes.append(
                f"{expected.name} is missing and there are several other notebooks: "
                f"{', '.join(p.name for p in notebooks_here)}"
            )
            return notes
    try:
        raw = json.loads(expected.read_text(encoding="utf-8"))
        nb = nbu.read(expected)
    except Exception as e:
        notes.append(f"{expected.name} is not a readable notebook ({type(e).__name__}: {str(e)[:80]})")
        return notes
    validator = MetadataValidator()
    known = set(_gradebook_sources(root, aid))
    fixed_version = stripped = 0
    last = {}
    for index, cell in enumerate(nb.cells):
        m = cell.get("metadata", {}).get("nbgrader")
        if isinstance(m, dict) and m.get("grade_id"):
            last[m["grade_id"]] = index
    duplicates = sorted(
        {
            nbu.grade_id(c)
            for i, c in enumerate(nb.cells)
            if nbu.grade_id(c) and last.get(nbu.grade_id(c)) != i
        }
    )
    for index, cell in enumerate(nb.cells):
        m = cell.get("metadata", {}).get("nbgrader")
        if m is None:
            continue
        # nbgrader 0.9.6 with add_missing_cells crashes on nbgrader metadata without a grade id, which is
        # what its own DeduplicateIds and OverwriteCells leave of a copied cell or an unknown id
        # (nbgrader#1083): remove such metadata entirely, keeping the last copy as nbgrader itself would.
        if (
            not isinstance(m, dict)
            or not m.get("grade_id")
            or m["grade_id"] not in known
            or last.get(m["grade_id"]) != index
        ):
            del cell.metadata["nbgrader"]
            stripped += 1
            continue
        if m.get("schema_version") != 3:
            m["schema_version"] = 3
            fixed_version += 1
        try:
            validator.validate_cell(cell)
        except Exception:
            del cell.metadata["nbgrader"]
            stripped += 1
    if fixed_version or stripped or raw.get("nbformat") != 4:
        _backup(root, student, aid)
        nbu.write(nb, expected)
        if duplicates:
            notes.append(f"cell(s) {', '.join(duplicates)} appear more than once; the last copy was graded")
        if fixed_version:
            notes.append(f"set the nbgrader schema version of {fixed_version} cell(s) back to 3")
        if stripped > len(duplicates):
            notes.append(
                f"removed unknown or broken nbgrader metadata from {stripped - len(duplicates)} cell(s)"
            )
    return notes


def scan(root: Path, aid: str, student: str) -> list[tamper.Finding]:
    path = root / "submitted" / student / aid / f"{aid}.ipynb"
    try:
        nb = nbu.read(path)
    except Exception:
        return []
    trusted = _trusted_ids(root, aid)
    return tamper.scan_notebook(nb, trusted)


def _trusted_ids(root: Path, aid: str) -> set[str] | None:
    try:
        with gradebook(root) as gb:
            nb = gb.find_notebook(aid, aid)
            return {c.name for c in nb.source_cells if c.locked}
    except Exception:
        return None


def _gradebook_sources(root: Path, aid: str) -> dict[str, tuple[str, bool]]:
    with gradebook(root) as gb:
        nb = gb.find_notebook(aid, aid)
        return {c.name: (c.source, bool(c.locked)) for c in nb.source_cells}


def find_killing_cell(root: Path, aid: str, student: str, timeout: int) -> int | None:
    """Index of the cell during which the kernel died, running the submission as nbgrader would (locked cells
    restored from the gradebook); None when the kernel survives."""
    import nbclient
    from nbclient.exceptions import DeadKernelError

    nb = nbu.read(root / "submitted" / student / aid / f"{aid}.ipynb")
    sources = _gradebook_sources(root, aid)
    for cell in nb.cells:
        gid = nbu.grade_id(cell)
        if gid in sources and sources[gid][1]:
            cell.source = sources[gid][0]
    current = {"index": None}

    def on_start(cell, cell_index):
        current["index"] = cell_index

    client = nbclient.NotebookClient(
        nb,
        kernel_name="python3",
        timeout=timeout,
        allow_errors=True,
        interrupt_on_timeout=True,
        on_cell_start=on_start,
        resources={"metadata": {"path": str(root / "submitted" / student / aid)}},
    )
    try:
        client.execute()
    except DeadKernelError:
        return current["index"]
    except Exception:
        return current["index"] if current["index"] is not None else None
    return None


def salvage(root: Path, aid: str, student: str, timeout: int, env: dict | None) -> tuple[bool, str]:
    """Grade a submission whose kernel died, without the cell that killed it. (graded?, note)."""
    path = root / "submitted" / student / aid / f"{aid}.ipynb"
    try:
        nb = nbu.read(path)
    except Exception as e:
        return False, f"could not be read ({type(e).__name__})"
    index = find_killing_cell(root, aid, student, timeout)
    if index is None:
        return False, "nbgrader could not grade it, and running it again did not show which cell fails"
    cell = nb.cells[index]
    gid = nbu.grade_id(cell)
    target = index
    if nbu.is_test(cell) or (gid and nbu.meta(cell).get("locked")):
        owner = nbu.answer_of(gid)
        target = next((i for i, c in enumerate(nb.cells) if nbu.grade_id(c) == owner), None)
        if target is None:
            return False, f"the kernel died in locked cell {index} ({gid}); no answer cell to blame"
    _backup(root, student, aid)
    killed = nb.cells[target]
    killed.source = f"raise RuntimeError({KILLED_NOTE!r})"
    if killed.cell_type == "code":
        killed.outputs = []
    nbu.write(nb, path)
    proc = nbgrader(root, "autograde", aid, "--student", student, "--force", env=env)
    if not (root / "autograded" / student / aid / f"{aid}.ipynb").exists():
        return False, f"the kernel died in cell {index}; grading without it failed too:\n{proc.stderr[-600:]}"
    what = f"cell {target}" + (f" ({nbu.grade_id(killed)})" if nbu.grade_id(killed) else "")
    return True, f"the kernel died in cell {index}; graded with {what} replaced by an error (review it)"


# ------------------------------------------------------------------------------------------------------------
# Feedback and grades


def hidden_lines(source_nb) -> set[str]:
    lines = set()
    for cell in source_nb.cells:
        inside, _ = nbu.split_regions(cell.source, nbu.HIDDEN)
        lines |= {" ".join(line.split()) for line in inside if len(line.strip()) >= 4}
    public = set()
    for cell in source_nb.cells:
        _, outside = nbu.split_regions(cell.source, nbu.HIDDEN)
        public |= {" ".join(line.split()) for line in outside}
    return lines - public


def html_text(page: str) -> str:
    page = re.sub(r"<(script|style)\b.*?</\1>", " ", page, flags=re.S | re.I)
    return html.unescape(re.sub(r"<[^>]+>", "", page))


def feedback_leaks(page: str, source_nb) -> list[str]:
    text = {" ".join(line.split()) for line in html_text(page).split("\n")}
    leaks = sorted(line for line in hidden_lines(source_nb) if line in text)
    if nbu.HIDDEN[0] in page:
        leaks.insert(0, nbu.HIDDEN[0])
    return leaks


def _fill_results(root: Path, aid: str, report: Report) -> None:
    from nbgrader.api import MissingEntry

    with gradebook(root) as gb:
        for (student, a), r in report.results.items():
            if a != aid:
                continue
            try:
                sub = gb.find_submission(aid, student)
            except MissingEntry:
                continue
            r.max_score = float(sub.max_score)
            r.late_penalty = float(sub.late_submission_penalty or 0.0)
            r.needs_manual = bool(sub.needs_manual_grade)
            if r.status != "failed":
                r.score = float(sub.score) - r.late_penalty
            if r.late_penalty:
                r.notes.append(
                    f"late by {sub.total_seconds_late / 3600:.1f} h: {r.late_penalty:g} points off"
                )


def grade(
    root: str | Path = ".",
    assignments: list[str] | None = None,
    *,
    collect_from: str | Path | None = None,
    outline: Outline | None = None,
    name_pattern: str = DEFAULT_NAME_PATTERN,
    env: dict | None = None,
    out: Callable[[str], None] = print,
) -> Report:
    """Grade every submission of `assignments` (default: all in source/); see the module docstring."""
    root = Path(root).resolve()
    outline = OUTLINE if outline is None else outline
    present = bld.discover(root)
    ids = list(assignments) if assignments else present
    unknown = [a for a in ids if a not in present]
    if unknown:
        raise ValueError(
            f"ASSIGNMENT {', '.join(unknown)}: no such source notebook; present: "
            f"{', '.join(present) or 'none'}"
        )
    missing = [a for a in ids if a not in outline]
    if missing:
        raise ValueError(
            f"ASSIGNMENT {', '.join(missing)} is not in the outline; known: {', '.join(outline)}"
        )
    report = Report(root, ids)
    if not ids:
        out("no assignments in source/; nothing to grade")
        return report
    ensure_config(root)
    timeout = int(
        (env or {}).get("COURSE_CELL_TIMEOUT")
        or os.environ.get("COURSE_CELL_TIMEOUT")
        or bld.load_config(root).Execute.timeout
    )
    prepare_gradebook(root, ids, outline)
    exchange = collect_from == "exchange"
    if exchange:
        report.problems += collect_exchange(root, ids, out, env)
    elif collect_from is not None:
        where = Path(collect_from)
        if where.is_dir():
            collect_folder(root, where, ids, out)
        elif where.is_file() and zipfile.is_zipfile(where):
            collect_zip(root, where, ids, out, name_pattern)
        else:
            raise ValueError(f"--from {collect_from}: not a folder, a zip file or 'exchange'")
    for aid in ids:
        students = sorted(p.parent.name for p in (root / "submitted").glob(f"*/{aid}") if p.is_dir())
        if not students:
            out(f"{aid}: no submissions")
            continue
        for s in students:
            r = report.results[(s, aid)] = Result(s, aid)
            if not _STUDENT_OK.match(s):
                r.notes.append("the student id has unusual characters")
            r.notes += repair(root, aid, s)
            r.findings = scan(root, aid, s)
        out(f"{aid}: autograding {len(students)} submission(s)")
        proc = nbgrader(root, "autograde", aid, "--force", env=env)
        for s in students:
            r = report.results[(s, aid)]
            if (root / "autograded" / s / aid / f"{aid}.ipynb").exists():
                continue
            graded, note = (
                salvage(root, aid, s, timeout, env)
                if _readable(root, aid, s)
                else (False, "not graded: the submission is not a readable notebook")
            )
            r.status = "salvaged" if graded else "failed"
            r.notes.append(note)
        if proc.returncode != 0 and all(
            r.status == "graded" for (s, a), r in report.results.items() if a == aid
        ):
            report.problems.append(
                f"nbgrader autograde {aid} exited with {proc.returncode}:\n{proc.stderr[-1500:]}"
            )
        fb = nbgrader(root, "generate_feedback", aid, "--force", env=env)
        if fb.returncode != 0:
            report.problems.append(f"nbgrader generate_feedback {aid} failed:\n{fb.stderr[-1500:]}")
        source_nb = nbu.read(bld.notebook_path(root, "source", aid))
        for page in sorted((root / "feedback").glob(f"*/{aid}/*.html")):
            leaks = feedback_leaks(page.read_text(encoding="utf-8"), source_nb)
            if leaks:
                page.unlink()  # a student must never receive it
                report.problems.append(
                    f"{page.relative_to(root)} contained hidden tests ({leaks[0][:40]!r}); removed"
                )
        if exchange:
            rel = nbgrader(root, "release_feedback", aid, env=env)
            if rel.returncode != 0:
                report.problems.append(f"nbgrader release_feedback {aid} failed:\n{rel.stderr[-1500:]}")
        _fill_results(root, aid, report)
    csv = root / GRADING_DIR / "grades.csv"
    csv.parent.mkdir(parents=True, exist_ok=True)
    exp = nbgrader(root, "export", "--to", str(csv), env=env)
    if exp.returncode == 0:
        report.csv = csv
    else:
        report.problems.append(f"nbgrader export failed:\n{exp.stderr[-1500:]}")
    return report


def _readable(root: Path, aid: str, student: str) -> bool:
    try:
        nbu.read(root / "submitted" / student / aid / f"{aid}.ipynb")
        return True
    except Exception:
        return False


# ------------------------------------------------------------------------------------------------------------
# Sample submissions and the demo


def new_course(dest: Path, source_root: Path, ids: list[str]) -> Path:
    """A fresh course directory at dest: the repository's nbgrader config and a copy of the given sources."""
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(bld.config_file(source_root), dest / bld.CONFIG_NAME)
    for aid in ids:
        shutil.copytree(source_root / "source" / aid, dest / "source" / aid)
    return dest


def sample_submissions(course: Path, ids: list[str]) -> dict[str, dict[str, object]]:
    """Write the solution and the blank release of each assignment as two students' submissions; the built
    student notebooks come from a fresh build in a scratch folder."""
    made: dict[str, dict[str, object]] = {}
    with tempfile.TemporaryDirectory(prefix="course-samples-") as scratch:
        bld.generate(course, ids, scratch)
        for aid in ids:
            release_nb = nbu.read(bld.notebook_path(scratch, "release", aid))
            source_nb = nbu.read(bld.notebook_path(course, "source", aid))
            for student, nb in (
                ("sample_solution", nbu.solution_submission(release_nb, source_nb)),
                ("sample_blank", copy.deepcopy(release_nb)),
            ):
                folder = course / "submitted" / student / aid
                folder.mkdir(parents=True, exist_ok=True)
                nbu.write(nb, folder / f"{aid}.ipynb")
                made.setdefault(student, {})[aid] = nb
    return made


def demo(
    root: str | Path = ".",
    *,
    outline: Outline | None = None,
    workdir: str | Path | None = None,
    out: Callable[[str], None] = print,
) -> Report:
    """The whole flow on sample students in a temporary course; the fixture stands in for an empty source/."""
    root = Path(root).resolve()
    ids = bld.discover(root)
    if not ids:
        fixture = bld.REPO_ROOT / "tests" / "fixtures" / "course"
        out(
            "source/ has no assignments yet: using the fixture course in "
            f"{fixture.relative_to(bld.REPO_ROOT)}"
        )
        from .outline import from_file

        root, outline, ids = fixture, from_file(fixture / "outline.py"), bld.discover(fixture)
    course = Path(workdir) if workdir else Path(tempfile.mkdtemp(prefix="course-demo-"))
    new_course(course, root, ids)
    sample_submissions(course, ids)
    out(f"demo course: {course} (students sample_solution and sample_blank)")
    report = grade(course, ids, outline=outline, out=out)
    out(f"feedback: {course / 'feedback'}; grades: {report.csv}")
    return report
