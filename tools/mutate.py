"""Mutation testing (`make mutate`): plant each bug of tools/mutants.py in a temporary copy of the repository,
run its tests there, and report which bugs the tests caught (killed) and which they missed (survived).

    python tools/mutate.py                      # every group, 2 workers
    python tools/mutate.py --group symbolic     # one group (repeatable)
    python tools/mutate.py --only fwd-sim-time-shift --only con-batch-first
    python tools/mutate.py --all-tests          # each mutant against its group's whole test paths
    python tools/mutate.py --list               # the mutants as one-line diffs; --check: only validate them

The working tree is never written: each worker copies COPY (tools/mutants.py) into a temporary directory
once, and for each mutant rewrites one file there, runs pytest (-x -q -p no:cacheprovider) with the copy's
lib/ and root first on PYTHONPATH (ahead of the editable install, which points at the working tree) and
bytecode caching off, then restores the file. Before any mutant runs, the script checks that the copy's
modules are the ones imported and that the unmutated tests pass; each group's sanity mutant must be killed.
A mutant whose tests exceed --timeout seconds counts as killed (a hang is a caught bug) and is reported so.

Exit status: 0 when every non-equivalent mutant is killed, 1 when one survives, 2 when the run is void (a
snippet no longer occurs exactly once, the copy is not what gets imported, the unmutated tests fail, a
sanity mutant survives, or pytest could not run a mutant's test paths).
"""

from __future__ import annotations

import argparse
import os
import queue
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from mutants import COPY, GROUPS, IMPORTS, Mutant

ROOT = Path(__file__).resolve().parent.parent
IGNORE = shutil.ignore_patterns("__pycache__", ".hypothesis", ".pytest_cache", "*.egg-info", "test-artifacts",
                                ".ipynb_checkpoints")
PYTEST = ("-x", "-q", "-p", "no:cacheprovider")


@dataclass
class Result:
    mutant: Mutant
    group: str
    status: str  # killed, survived, timeout (a kind of killed), error
    seconds: float
    detail: str


def _find(group_of, ids):
    unknown = [i for i in ids if i not in group_of]
    if unknown:
        sys.exit(f"unknown mutant id(s): {', '.join(unknown)} (see --list)")


def validate(mutants: list[tuple[str, Mutant]]) -> list[str]:
    """What is wrong with the list: missing files, snippets not found exactly once, no-op or duplicate ids."""
    problems, seen = [], set()
    for _, m in mutants:
        if m.id in seen:
            problems.append(f"{m.id}: duplicate id")
        seen.add(m.id)
        path = ROOT / m.file
        if not path.is_file():
            problems.append(f"{m.id}: {m.file} does not exist")
            continue
        count = path.read_text().count(m.original)
        if count != 1:
            problems.append(f"{m.id}: the snippet occurs {count} times in {m.file}, expected exactly once: "
                            f"{m.original!r}")
        if m.original == m.replacement:
            problems.append(f"{m.id}: the replacement equals the original")
        if not m.tests:
            problems.append(f"{m.id}: no test paths")
        for t in m.tests:
            if not (ROOT / t.split("::")[0]).exists():
                problems.append(f"{m.id}: test path {t} does not exist")
    return problems


def covering(tests) -> list[str]:
    """The distinct test paths, in first-seen order, without those inside another listed directory."""
    tests = list(dict.fromkeys(tests))
    dirs = [t for t in tests if (ROOT / t).is_dir()]
    return [t for t in tests if not any(t != d and t.startswith(d.rstrip("/") + "/") for d in dirs)]


def one_line_diff(m: Mutant) -> str:
    a, b = m.original.splitlines(), m.replacement.splitlines()
    for x, y in zip(a, b, strict=False):
        if x != y:
            return f"- {x.strip()}\n    + {y.strip()}"
    return f"- {' / '.join(s.strip() for s in a)}\n    + {' / '.join(s.strip() for s in b)}"


def make_copy(dest: Path) -> None:
    dest.mkdir(parents=True)
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=IGNORE)
        elif src.is_file():
            shutil.copy2(src, dest / name)


def environment(copy: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(copy / "lib"), str(copy)])
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # no stale .pyc can stand in for a mutated source of the same size
    env.setdefault("HYPOTHESIS_PROFILE", "ci")
    return env


def run_pytest(copy: Path, tests, timeout: float):
    """(returncode or None on timeout, output, seconds) of pytest on `tests` inside the copy."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "pytest", *tests, *PYTEST], cwd=copy,
                            env=environment(copy), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        rc = proc.returncode
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # the session this script started for pytest, and only it
        out, _ = proc.communicate()
        rc = None
    return rc, out, time.perf_counter() - start


def first_failure(out: str) -> str:
    for line in out.splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            return line.split(" - ")[0].split(" ", 1)[1]
    tail = [ln for ln in out.splitlines() if ln.strip()]
    return tail[-1] if tail else ""


def check_imports(copy: Path, groups) -> list[str]:
    modules = sorted({mod for g in groups for mod in IMPORTS.get(g, ())})
    if not modules:
        return []
    code = "import importlib\n" + "".join(f"print(importlib.import_module({m!r}).__file__)\n"
                                          for m in modules)
    out = subprocess.run([sys.executable, "-c", code], cwd=copy, env=environment(copy), capture_output=True,
                         text=True, timeout=120)
    if out.returncode != 0:
        return [f"importing {', '.join(modules)} in the copy failed:\n{out.stderr}"]
    problems = []
    for mod, path in zip(modules, out.stdout.split(), strict=True):
        if not Path(path).resolve().is_relative_to(copy.resolve()):
            problems.append(f"{mod} is imported from {path}, not from the copy {copy}: the mutants would "
                            "not be tested (is PYTHONPATH overridden?)")
    return problems


def run_mutant(m: Mutant, group: str, workers: queue.Queue, all_tests: dict, timeout: float,
               pristine: dict) -> Result:
    copy = workers.get()
    target = copy / m.file
    try:
        target.write_text(pristine[m.file].replace(m.original, m.replacement))
        tests = all_tests[group] if all_tests else m.tests
        rc, out, secs = run_pytest(copy, tests, timeout)
    finally:
        target.write_text(pristine[m.file])
        workers.put(copy)
    if rc is None:
        return Result(m, group, "timeout", secs, f"no result within {timeout:g} s (a hang counts as killed)")
    if rc in (1, 2):  # tests failed, or collection failed (an import-time crash)
        return Result(m, group, "killed", secs, first_failure(out))
    if rc == 0:
        return Result(m, group, "survived", secs, "all tests passed")
    return Result(m, group, "error", secs, f"pytest exit status {rc}: {first_failure(out)}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--group", action="append", choices=sorted(GROUPS), help="run this group (repeatable)")
    ap.add_argument("--only", action="append", default=[], metavar="ID",
                    help="run only this mutant (repeatable)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds per mutant (default 180)")
    ap.add_argument("--all-tests", action="store_true",
                    help="run each group's whole test paths for every mutant")
    ap.add_argument("--list", action="store_true", help="print the mutants and exit")
    ap.add_argument("--check", action="store_true", help="validate the list and exit")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies (their path is printed)")
    args = ap.parse_args(argv)

    groups = args.group or list(GROUPS)
    group_of = {m.id: g for g in GROUPS for m in GROUPS[g]}
    _find(group_of, args.only)
    if args.only:
        groups = sorted({group_of[i] for i in args.only}, key=list(GROUPS).index)
    chosen = [(g, m) for g in groups for m in GROUPS[g] if not args.only or m.id in args.only or m.sanity]
    if args.list:
        for g, m in chosen:
            mark = " [sanity]" if m.sanity else f" [equivalent: {m.equivalent}]" if m.equivalent else ""
            print(f"{g:9s} {m.id}{mark}  ({m.file}) {m.description}\n    {one_line_diff(m)}")
        return 0
    problems = validate(chosen)
    if problems:
        print("the mutant list does not match the code:\n  " + "\n  ".join(problems), file=sys.stderr)
        return 2
    if args.check:
        print(f"{len(chosen)} mutants in {', '.join(groups)}: every snippet occurs exactly once")
        return 0

    # The tests a group's mutants use, in first-seen order: the unmutated baseline, and --all-tests.
    paths = {g: covering(t for gg, m in chosen if gg == g for t in m.tests) for g in groups}
    pristine = {m.file: (ROOT / m.file).read_text() for _, m in chosen}
    start = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="robodyn-mutate-"))
    try:
        copies = [tmp / f"worker{i}" for i in range(max(1, args.jobs))]
        for c in copies:
            make_copy(c)
        problems = check_imports(copies[0], groups)
        if problems:
            print("\n".join(problems), file=sys.stderr)
            return 2
        workers: queue.Queue = queue.Queue()
        for c in copies:
            workers.put(c)

        def baseline(g):
            c = workers.get()
            try:
                return g, run_pytest(c, paths[g], args.timeout * 2)
            finally:
                workers.put(c)

        with ThreadPoolExecutor(len(copies)) as pool:
            for g, (rc, out, secs) in pool.map(baseline, groups):
                print(f"baseline {g}: {' '.join(paths[g])}: "
                      f"{'passed' if rc == 0 else 'FAILED'} in {secs:.1f} s", flush=True)
                if rc != 0:
                    print(out[-3000:], file=sys.stderr)
                    print("the unmutated tests fail: fix them before judging mutants", file=sys.stderr)
                    return 2
            order = sorted(chosen, key=lambda gm: not gm[1].sanity)  # sanity mutants first
            futures = [pool.submit(run_mutant, m, g, workers, paths if args.all_tests else {}, args.timeout,
                                   pristine) for g, m in order]
            results = []
            for f in futures:
                r = f.result()
                results.append(r)
                print(f"  {r.status:8s} {r.seconds:5.1f} s  {r.group}/{r.mutant.id}: {r.detail}", flush=True)
    finally:
        if args.keep:
            print(f"copies kept in {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    return report(results, groups, time.perf_counter() - start, args.jobs)


def report(results: list[Result], groups, wall: float, jobs: int) -> int:
    print()
    w = max(len(r.mutant.id) for r in results)
    print(f"{'group':9s} {'mutant':{w}s} {'status':10s} {'time':>6s}  description")
    for r in results:
        status = r.status + (" (eq)" if r.mutant.equivalent else "")
        print(f"{r.group:9s} {r.mutant.id:{w}s} {status:10s} {r.seconds:5.1f}s  {r.mutant.description}")
    print()
    code = 0
    for r in results:
        if r.mutant.sanity and r.status not in ("killed", "timeout"):
            print(f"VOID: the sanity mutant {r.group}/{r.mutant.id} was not killed ({r.detail}): the tests "
                  "are not running the mutated copy", file=sys.stderr)
            code = 2
        if r.status == "error":
            print(f"VOID: {r.group}/{r.mutant.id}: {r.detail}", file=sys.stderr)
            code = 2
    for g in groups:
        rs = [r for r in results if r.group == g and not r.mutant.sanity]
        counted = [r for r in rs if not r.mutant.equivalent]
        killed = [r for r in counted if r.status in ("killed", "timeout")]
        survivors = [r for r in counted if r.status == "survived"]
        eq = [r for r in rs if r.mutant.equivalent]
        rate = 100.0 * len(killed) / len(counted) if counted else 100.0
        hangs = sum(r.status == "timeout" for r in killed)
        print(f"{g}: {len(killed)}/{len(counted)} killed ({rate:.1f}%)"
              + (f", {hangs} by timeout" if hangs else "")
              + (f"; {len(eq)} equivalent not counted" if eq else ""))
        for r in eq:
            note = ("survived, as expected" if r.status == "survived"
                    else "killed: the equivalence mark looks wrong")
            print(f"  equivalent {r.mutant.id}: {r.mutant.equivalent} ({note})")
        for r in survivors:
            print(f"  SURVIVED {r.mutant.id} ({r.mutant.file}): {r.mutant.description}")
            print(f"    {one_line_diff(r.mutant)}")
        if survivors and code == 0:
            code = 1
    print(f"{len(results)} mutants in {wall:.0f} s wall time with {jobs} workers")
    return code


if __name__ == "__main__":
    sys.exit(main())
