"""`make bench`: run every benchmark module and print one table of robodyn against its baselines.

Each module in this package that defines run() -> list[Row] is one section; run one section with
`python -m bench NAME` (e.g. `python -m bench dynamics`). Exit status 1 if any row misses its target.
"""

from __future__ import annotations

import importlib
import pkgutil
import platform
import sys

import numpy as np

from ._timing import fmt_time

SECTIONS = ["dynamics", "symbolic", "widgets", "course"]


def machine() -> str:
    import os

    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def main(argv: list[str]) -> int:
    import bench

    present = {m.name for m in pkgutil.iter_modules(bench.__path__) if not m.name.startswith("_")}
    wanted = argv or [s for s in SECTIONS if s in present] + sorted(present - set(SECTIONS))
    print(f"machine: {machine()}\n")
    print(f"| {'case':58} | {'robodyn':>10} | {'baseline':38} | {'baseline time':>13} | {'ratio':>8} | target |")
    print(f"|{'-' * 60}|{'-' * 12}|{'-' * 40}|{'-' * 15}|{'-' * 10}|--------|")
    failed = 0
    for name in wanted:
        if name not in present:
            print(f"no benchmark section {name!r}; known: {', '.join(sorted(present))}")
            return 2
        mod = importlib.import_module(f"bench.{name}")
        for row in mod.run():
            ratio = "-" if row.ratio is None else f"{row.ratio:.1f}x"
            if row.target is not None:
                target = f">= {row.target:g}x"
            elif row.limit_s is not None:
                target = f"<= {fmt_time(row.limit_s)}"
            else:
                target = ""
            mark = {True: " ok", False: " MISS", None: ""}[row.ok]
            failed += row.ok is False
            print(f"| {row.case:58} | {fmt_time(row.ours_s):>10} | {row.baseline:38} | "
                  f"{fmt_time(row.baseline_s):>13} | {ratio:>8} | {target}{mark} |", flush=True)
    print(f"\n{failed} target(s) missed" if failed else "\nall targets met")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
