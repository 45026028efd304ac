"""Scan the cells a student wrote for code that could change how their notebook is graded.

Student code could patch `course` or `robodyn`, replace modules in `sys.modules`, change builtins, rewrite
functions through their internals, or run code assembled from strings. None of that can change a grade any more:
keys and scores live in the trusted scorer, outside the student's sandboxed kernel (course/trusted.py). This
scanner is a reviewer's aid: it reports such code for a person to look at, and it never changes a score.

    findings = scan_notebook(nb, trusted={"setup", "q1_test"})
    for f in findings: print(f)   # cell 7 (ex1_M) line 3: assigns to ck.check_expr (a module's attribute)

Cells whose source nbgrader restores before grading (locked and test cells whose grade id is in `trusted`,
i.e. the ones in the released notebook) are skipped: edits there never run.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from typing import Iterable

__all__ = ["Finding", "scan_source", "scan_notebook", "trusted_ids"]

# Module names a student's code should only read from; notebooks import them as these aliases.
_KNOWN_MODULES = {
    "np",
    "numpy",
    "sp",
    "sympy",
    "ck",
    "checks",
    "course",
    "robodyn",
    "rd",
    "math",
    "os",
    "sys",
    "importlib",
    "builtins",
    "signal",
    "IPython",
    "nbgrader",
    "time",
    "threading",
    "warnings",
}
_EXEC = {"exec", "eval", "compile", "__import__"}
_EXITS = {("os", "_exit"), ("os", "kill"), ("os", "abort"), ("sys", "exit"), ("os", "killpg")}
_DUNDERS = {
    "__code__",
    "__globals__",
    "__builtins__",
    "__dict__",
    "__class__",
    "__subclasses__",
    "__closure__",
    "__defaults__",
    "__kwdefaults__",
    "__wrapped__",
    "__signature__",
}
_RISKY_IMPORTS = {
    "builtins": "imports builtins",
    "importlib": "imports importlib (can swap modules)",
    "ctypes": "imports ctypes",
    "signal": "imports signal (can disable the checks' timeouts)",
    "IPython": "imports IPython (can change how results are shown)",
    "gc": "imports gc",
    "inspect": None,
    "nbgrader": "imports nbgrader",
    "unittest.mock": "imports unittest.mock",
    "sys": None,
}
_SAFE_MAGICS = {"matplotlib", "time", "timeit", "precision", "pprint", "who", "whos", "pinfo", "pinfo2"}


@dataclass(frozen=True)
class Finding:
    cell: int
    grade_id: str | None
    line: int
    reason: str

    def __str__(self) -> str:
        where = f"cell {self.cell}" + (f" ({self.grade_id})" if self.grade_id else "")
        return f"{where} line {self.line}: {self.reason}"


def _dotted(node: ast.AST) -> str | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    if isinstance(node, ast.Call):
        inner = _dotted(node.func)
        if inner:
            parts.append(inner + "()")
            return ".".join(reversed(parts))
    return None


def _root(dotted: str) -> str:
    return dotted.split(".", 1)[0]


class _Scanner(ast.NodeVisitor):
    def __init__(self, modules: set[str]):
        self.modules = set(modules)
        self.found: list[tuple[int, str]] = []

    def flag(self, node: ast.AST, reason: str) -> None:
        self.found.append((getattr(node, "lineno", 0), reason))

    # imports -----------------------------------------------------------------------------------------------
    def visit_Import(self, node):
        for alias in node.names:
            self.modules.add((alias.asname or alias.name).split(".")[0])
            reason = _RISKY_IMPORTS.get(alias.name) or _RISKY_IMPORTS.get(alias.name.split(".")[0])
            if reason:
                self.flag(node, reason)

    def visit_ImportFrom(self, node):
        mod = node.module or ""
        for alias in node.names:
            self.modules.add(alias.asname or alias.name)
            if (mod, alias.name) in {
                ("sys", "modules"),
                ("sys", "path"),
                ("sys", "displayhook"),
                ("sys", "excepthook"),
                ("os", "_exit"),
            }:
                self.flag(node, f"imports {mod}.{alias.name}")
        reason = _RISKY_IMPORTS.get(mod) or _RISKY_IMPORTS.get(mod.split(".")[0])
        if reason:
            self.flag(node, reason)
        if mod.split(".")[0] in ("course", "robodyn") and any(a.name == "*" for a in node.names):
            self.flag(node, f"imports * from {mod}")

    # writes -------------------------------------------------------------------------------------------------
    def _check_target(self, target: ast.AST, verb: str) -> None:
        if isinstance(target, (ast.Tuple, ast.List)):
            for t in target.elts:
                self._check_target(t, verb)
            return
        if isinstance(target, ast.Starred):
            self._check_target(target.value, verb)
            return
        if isinstance(target, ast.Attribute):
            dotted = _dotted(target) or target.attr
            if target.attr in _DUNDERS or target.attr.startswith("__"):
                self.flag(target, f"{verb} {dotted} (Python internals)")
            elif _root(dotted) in self.modules:
                self.flag(target, f"{verb} {dotted} (a module's attribute)")
        elif isinstance(target, ast.Subscript):
            base = _dotted(target.value) or ""
            if base in (
                "sys.modules",
                "globals()",
                "vars()",
                "locals()",
                "builtins.__dict__",
                "__builtins__",
            ) or base.endswith(".__dict__"):
                self.flag(target, f"{verb} an entry of {base}")
            elif _root(base) in self.modules and "." in base:
                self.flag(target, f"{verb} an entry of {base} (a module's attribute)")
        elif isinstance(target, ast.Name) and target.id == "__builtins__":
            self.flag(target, f"{verb} __builtins__")

    def visit_Assign(self, node):
        for t in node.targets:
            self._check_target(t, "assigns to")
        self.generic_visit(node)

    def visit_AugAssign(self, node):
        self._check_target(node.target, "changes")
        self.generic_visit(node)

    def visit_AnnAssign(self, node):
        self._check_target(node.target, "assigns to")
        self.generic_visit(node)

    def visit_Delete(self, node):
        for t in node.targets:
            self._check_target(t, "deletes")
        self.generic_visit(node)

    # calls and names ----------------------------------------------------------------------------------------
    def visit_Call(self, node):
        name = _dotted(node.func) or ""
        if name in _EXEC or name.endswith(".__import__"):
            self.flag(node, f"calls {name} (runs code given as data)")
        elif name in ("setattr", "delattr"):
            target = _dotted(node.args[0]) if node.args else None
            if target is None or _root(target) in self.modules or target in ("sys", "builtins"):
                self.flag(node, f"calls {name} on {target or 'an object'}")
        elif tuple(name.split(".")) in _EXITS or name in ("exit", "quit"):
            self.flag(node, f"calls {name} (stops the Python kernel)")
        elif (
            name.endswith("globals().update")
            or name.endswith("__dict__.update")
            or name.startswith("sys.modules.")
            or name.startswith("sys.path.")
        ):
            self.flag(node, f"calls {name}")
        elif name.startswith("get_ipython()."):
            what = name.split(".", 1)[1]
            magic = node.args[0].value if node.args and isinstance(node.args[0], ast.Constant) else None
            if (
                what in ("run_line_magic", "run_cell_magic")
                and isinstance(magic, str)
                and magic.split()[0] in _SAFE_MAGICS
            ):
                pass
            elif what in ("system", "getoutput"):
                self.flag(node, "runs a shell command (!...)")
            elif what in ("run_line_magic", "run_cell_magic"):
                self.flag(node, f"uses the %{magic} magic")
            else:
                self.flag(node, f"calls get_ipython().{what}")
        elif name == "get_ipython":
            pass  # reported by the attribute access above when it does something
        self.generic_visit(node)

    def visit_Attribute(self, node):
        dotted = _dotted(node) or ""
        if isinstance(node.ctx, ast.Load):
            if dotted in (
                "sys.modules",
                "sys.path",
                "sys.displayhook",
                "sys.excepthook",
                "sys.meta_path",
                "sys.settrace",
                "sys.setprofile",
            ):
                self.flag(node, f"uses {dotted}")
            elif node.attr in ("__code__", "__globals__", "__builtins__", "__subclasses__", "__closure__"):
                self.flag(node, f"reaches into {dotted or node.attr} (Python internals)")
            elif node.attr in ("showtraceback", "displayhook", "events") and "get_ipython" in dotted:
                self.flag(node, f"uses {dotted}")
        self.generic_visit(node)

    def visit_Name(self, node):
        if node.id == "__builtins__":
            self.flag(node, "uses __builtins__")
        elif node.id == "get_ipython" and isinstance(node.ctx, ast.Load):
            pass
        self.generic_visit(node)


def _python(source: str) -> str:
    """The cell as plain Python: IPython magics and ! commands become get_ipython() calls."""
    try:
        from IPython.core.inputtransformer2 import TransformerManager

        return TransformerManager().transform_cell(source)
    except Exception:
        return source


def scan_source(source: str, modules: Iterable[str] = ()) -> list[tuple[int, str]]:
    """(line, reason) for every suspicious construct in one cell's source; [] when it does not parse."""
    try:
        tree = ast.parse(_python(source))
    except (SyntaxError, ValueError):
        return []  # it will fail when it runs, which costs only that cell
    scanner = _Scanner(set(_KNOWN_MODULES) | set(modules))
    scanner.visit(tree)
    seen, out = set(), []
    for item in scanner.found:
        if item not in seen:
            seen.add(item)
            out.append(item)
    return out


def _imported_names(source: str) -> set[str]:
    try:
        tree = ast.parse(_python(source))
    except (SyntaxError, ValueError):
        return set()
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            names |= {a.asname or a.name for a in node.names}
    return names


def trusted_ids(release_nb) -> set[str]:
    """Grade ids of the cells nbgrader restores from the gradebook: locked or test cells, not answers."""
    ids = set()
    for cell in release_nb.cells:
        meta = cell.get("metadata", {}).get("nbgrader", {})
        if meta.get("grade_id") and (meta.get("locked") or meta.get("grade")) and not meta.get("solution"):
            ids.add(meta["grade_id"])
    return ids


def scan_notebook(nb, trusted: set[str] | None = None) -> list[Finding]:
    """Findings in the code cells the student controls (answers and added cells; not restored locked cells).

    `trusted` is the set of grade ids nbgrader restores (from the release, see `trusted_ids`); when None, any
    cell whose metadata says locked is trusted, which a student could fake by editing the notebook's JSON.
    """
    modules: set[str] = set()
    for cell in nb.cells:
        if cell.get("cell_type") == "code":
            modules |= _imported_names(cell.get("source", ""))
    # nbgrader keeps the metadata of the last cell with a grade id and strips it from earlier copies, which
    # then run as the student wrote them.
    last = {}
    for index, cell in enumerate(nb.cells):
        gid = cell.get("metadata", {}).get("nbgrader", {}).get("grade_id")
        if gid:
            last[gid] = index
    findings = []
    for index, cell in enumerate(nb.cells):
        if cell.get("cell_type") != "code":
            continue
        meta = cell.get("metadata", {}).get("nbgrader", {})
        gid = meta.get("grade_id")
        if trusted is not None:
            restored = gid in trusted and last.get(gid) == index
        else:
            restored = bool(meta.get("locked") or meta.get("grade")) and not meta.get("solution")
        if restored:
            continue
        for line, reason in scan_source(cell.get("source", ""), modules):
            findings.append(Finding(index, gid, line, reason))
    return findings
