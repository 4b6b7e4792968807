"""The sources the compiled kernels read, and their digest: the key of the kernel cache.

numba checks a cached kernel against its own source file only, not against the kernels and
constants it takes from other modules. So the cache is keyed on the code of the modules that
hold kernels and of every xt28 module they import, directly or not (module-level imports; those
under `if TYPE_CHECKING:` load nothing). Each module counts by its syntax tree without
docstrings, so an edit of a docstring, a comment or the layout keeps the cache, and an edit of a
module no kernel reads (a bag reader, a node, the command line) is not seen at all.

Parsing the ~30 modules costs some tens of milliseconds on every start-up, so each module's
digest and imports are remembered by its size and modification time (`sources-<checkout>.json`
beside the caches, one per checkout); a start-up with nothing edited only looks at the files'
stamps.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import tempfile
from pathlib import Path

PACKAGES = ("xt28_sim", "xt28_control")
"""The packages that may hold kernels (their `ros` nodes aside, which never do)."""

KERNEL_MARKERS = frozenset({"compiled", "seam", "jitable"})
"""The names (of `xt28_sim.model.compiled`) that make a module a kernel module: used as a
decorator or called."""


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    """`tree` without the docstrings of its module, classes and functions."""
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
                and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):  # fmt: skip
            node.body = body[1:] or [ast.Pass()]
    return tree


def _is_kernel_module(tree: ast.Module) -> bool:
    def marker(expr: ast.AST) -> bool:
        return isinstance(expr, ast.Name) and expr.id in KERNEL_MARKERS

    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if any(marker(d) or (isinstance(d, ast.Call) and marker(d.func))
                   for d in node.decorator_list):  # fmt: skip
                return True
        elif isinstance(node, ast.Call) and marker(node.func):
            return True
    return False


def _imported_modules(tree: ast.Module, package: str) -> list[str]:
    """The xt28 modules (or names in them) that a module of `package` imports at its top level."""
    found: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            found.add(base)
            found.update(f"{base}.{a.name}" for a in node.names)
    return sorted(name for name in found if name.startswith("xt28"))


def _analyse(path: Path, package: str) -> dict:
    tree = ast.parse(path.read_bytes(), filename=str(path))
    kernels = _is_kernel_module(tree)
    imports = _imported_modules(tree, package)
    digest = hashlib.sha256(ast.dump(_strip_docstrings(tree)).encode()).hexdigest()
    return {"kernels": kernels, "imports": imports, "digest": digest}


class SourceIndex:
    """Each module's analysis under `root`, remembered in `memo` by the file's size and time."""

    def __init__(self, root: Path, memo: Path | None) -> None:
        self.root = root
        self.memo = memo
        self._known: dict = {}
        if memo is not None and memo.is_file():
            try:
                self._known = json.loads(memo.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                self._known = {}
        self._changed = False

    def modules(self) -> dict[str, Path]:
        """Every xt28 module under the root (dotted name -> file)."""
        found = {}
        for package in sorted(p.name for p in self.root.glob("xt28*") if p.is_dir()):
            for path in sorted((self.root / package).rglob("*.py")):
                parts = path.relative_to(self.root).with_suffix("").parts
                found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
        return found

    def analysis(self, path: Path) -> dict:
        stat = path.stat()
        stamp = [stat.st_size, stat.st_mtime_ns]
        relative = path.relative_to(self.root)
        entry = self._known.get(relative.as_posix())
        if entry is None or entry.get("stamp") != stamp:
            entry = {"stamp": stamp, **_analyse(path, ".".join(relative.parent.parts))}
            self._known[relative.as_posix()] = entry
            self._changed = True
        return entry

    def save(self) -> None:
        """Write what was learnt (atomically: workers start at the same time)."""
        if self.memo is None or not self._changed:
            return
        try:
            self.memo.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.memo.parent, suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump(self._known, out)
            os.replace(tmp, self.memo)
        except OSError:
            pass  # a read-only cache: the next start-up parses again


def kernel_modules(root: Path, memo: Path | None = None) -> dict[str, str]:
    """The modules the kernels read (the kernel modules and all they import), name -> digest."""
    index = SourceIndex(root, memo)
    modules = index.modules()
    pending = [
        name for name, path in modules.items()
        if name.split(".")[0] in PACKAGES and "ros" not in name.split(".")
        and index.analysis(path)["kernels"]
    ]  # fmt: skip
    read: dict[str, str] = {}
    while pending:
        name = pending.pop()
        if name in read or name not in modules:
            continue  # seen, or a name imported from a module (the module is in the list too)
        entry = index.analysis(modules[name])
        read[name] = entry["digest"]
        pending.extend(entry["imports"])
    index.save()
    return dict(sorted(read.items()))


def kernel_digest(root: Path, memo: Path | None = None) -> str:
    """One digest of what the kernels read."""
    digest = hashlib.sha256()
    for name, module_digest in kernel_modules(root, memo).items():
        digest.update(f"{name}={module_digest}\n".encode())
    return digest.hexdigest()
