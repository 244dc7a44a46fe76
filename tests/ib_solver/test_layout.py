"""The package's architecture, checked from its sources: folders are layers, no import
loops, two I/O modules open files."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2] / "ib_solver"
#: each folder may import from the folders before it, and from itself
LAYERS = ["mesh", "fields", "fluid", "ib", "run"]


def _modules():
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = ("ib_solver",) + f.relative_to(ROOT).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def _imports(mods):
    """Every ib_solver module each module imports, at module level or inside functions."""
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            edges[m] |= {n for n in names if n in mods and n != m}
    return edges


def test_folders_are_layers():
    mods = _modules()
    for m, targets in _imports(mods).items():
        if m.count(".") < 2 and m.split(".")[-1] not in LAYERS:
            continue  # ib_solver/__init__, __main__: the top may use every layer
        layer = m.split(".")[1]
        for t in targets:
            tl = t.split(".")[1] if t.count(".") >= 1 else None
            assert tl in LAYERS and LAYERS.index(tl) <= LAYERS.index(layer), (m, t)


def test_no_import_loops():
    edges = _imports(_modules())
    state, loops = {}, []

    def visit(u, path):
        state[u] = 1
        for v in sorted(edges[u]):
            if state.get(v) == 1:
                loops.append(path[path.index(v):] + [v])
            elif v not in state:
                visit(v, path + [v])
        state[u] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m, [m])
    assert not loops, loops


def test_only_the_io_modules_open_files():
    for f in ROOT.rglob("*.py"):
        if f.relative_to(ROOT).as_posix() in ("run/io.py", "run/vtkhdf.py"):
            continue
        text = f.read_text()
        for call in ("open(", "h5py", ".write_text(", ".read_text(", "np.save", "np.load"):
            assert call not in text, (f, call)
