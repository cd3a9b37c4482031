"""The package's import structure: no cycles, no upward imports, and no
module using another module's private names.

The imports are read from the source with ``ast`` (nothing is imported):
every ``import`` and ``from ... import`` anywhere in a file (module level,
inside functions and classes, under ``if`` or ``try``), relative or
absolute, that names a module of ``rigidkit``.  ``from X import n`` is an
import of the module ``X.n`` where that is a module and of ``X`` otherwise;
importing ``rigidkit.a.b`` does not count as importing the package
``rigidkit.a`` (Python runs the package's ``__init__`` first, but the code
depends only on what it names).  Imports of other libraries are not
checked.

The three rules:

(a) **No cycle**, however the imports are placed: an import inside a
    function that closes a cycle is a cycle, only a deferred one.

(b) **No upward import**: :data:`LAYERS` lists the layers from the bottom
    up, written once here.  A module may import modules of its own layer
    (a cycle among them is rule (a)'s) and of the layers below, never one
    above.  Every module must be in a layer, so a new module is placed on
    purpose (an entry ``X.*`` places the submodules of a package at once).
    The order is DESIGN.md's: the kernels; the leaf helpers (status
    codes, the one dtype/tolerance/backend policy); the Array API
    implementation ``_xp`` (``_common``, then its family modules in the
    order they build on each other, then the package that re-exports
    them); dispatch, error diagnosis and the registry; the functional API (the
    family modules); the objects, strictly ordered as they build on each
    other (``_frames`` labels and the shared batch < ``vectors`` <
    ``rotation`` < ``pose``); ``frame_graph`` (it composes Poses, so it
    sits above ``pose``); ``frames`` (the former module, a re-export of
    the five public names it held); the package ``rigidkit`` (the public
    facade, which re-exports all of the above); and the consumers of the
    public API, ``plot`` and the ``cli`` (with ``__main__`` over it).

(c) **No private name of another module**: a name with a leading
    underscore (``_tol``; not a dunder such as ``__version__``) belongs to
    the module that defines it, whatever the module.  No other module may import it
    (``from .matrices import _tol``) or read it as an attribute of the
    imported module (``_mx._tol``; attributes of classes and instances,
    such as ``Pose._new``, are the objects' own protocol and not checked).
    Public names of any module may be imported, and the shared private
    API of the package is the *public* names of its *private modules* (``_frames``, ``_policy``, ``_dispatch``,
    ``_xp._common``, ...): the leading underscore on a module says "not for
    users", the one on a name says "not for other modules".  Importing a
    private module itself (``from . import _dispatch``) is fine.  So what
    two modules share goes to a shared private module under a public name,
    where each reader can see it is shared.

Each rule is shown to fire by the tests at the end, which run the checker
on small packages written for the purpose.
"""

from __future__ import annotations

import ast
import pathlib
import textwrap

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "rigidkit"

# From the bottom up.  An entry names one module; "X.*" names the submodules
# of X that no entry names (the longest such X wins).
LAYERS = [
    ["rigidkit._kernels", "rigidkit._kernels._gufuncs"],  # the compiled gufuncs and the constants they export
    ["rigidkit._status", "rigidkit._policy"],  # status codes; the one dtype/tolerance/backend policy
    # the Array API implementation, family by family as they build on each other
    ["rigidkit._xp._common"],
    ["rigidkit._xp.matrices"],
    ["rigidkit._xp.coordinates", "rigidkit._xp.quaternions"],
    ["rigidkit._xp.axis_angle", "rigidkit._xp.euler"],
    ["rigidkit._xp.poses"],
    ["rigidkit._xp"],  # the package, which re-exports them
    ["rigidkit._dispatch", "rigidkit._errors", "rigidkit._registry"],
    [  # the functional API
        "rigidkit.axis_angle",
        "rigidkit.coordinates",
        "rigidkit.davenport",
        "rigidkit.euler",
        "rigidkit.matrices",
        "rigidkit.poses",
        "rigidkit.quaternions",
        "rigidkit.alignment",  # align_vectors (issue 14), over quaternions
        "rigidkit.groups",  # quat_group, quat_reduce (issue 14), over quaternions
    ],
    ["rigidkit._frames"],  # frame labels and checks, what Rotation and Pose share
    ["rigidkit.vectors"],
    ["rigidkit.rotation"],
    ["rigidkit.pose", "rigidkit.spline"],  # spline takes a Rotation (or quaternions)
    ["rigidkit.urdf"],  # URDF robots (issue 15): over pose; frame_graph imports it lazily
    ["rigidkit.frame_graph"],
    ["rigidkit.frames"],  # the former module name: a re-export
    ["rigidkit"],  # the public facade
    # over the public API (cli may become a package); rigidkit.scipy, scipy's interface (issue 14)
    ["rigidkit.plot", "rigidkit.cli", "rigidkit.cli.*", "rigidkit.scipy", "rigidkit.scipy.*"],
    ["rigidkit.__main__"],
]


def modules_of(root, package):
    """``{module name: source path}`` for the ``.py`` files under ``root``
    (the directory of ``package``)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def extension_modules(root, package):
    """The compiled modules that meson.build builds (``py.extension_module``)
    under ``root``: they are imported like the others but have no source."""
    out = set()
    for build in root.rglob("meson.build"):
        text = build.read_text()  # not Python: the call's first string is the name
        for call in text.split("py.extension_module(")[1:]:
            name = call.split("'")[1]
            subdir = call.split("subdir:")[1].split("'")[1] if "subdir:" in call else ""
            out.add(".".join([*subdir.split("/"), name]) if subdir else f"{package}.{name}")
    return out


class Import:
    """One import edge: ``source`` (line ``line``) uses ``target``, and the
    private names it takes from it (imported or read as attributes)."""

    def __init__(self, source, line, target, private=()):
        self.source, self.line, self.target, self.private = source, line, target, tuple(private)

    def where(self, paths):
        path = paths[self.source]
        return f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}:{self.line}"


def _is_private(name):
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def imports_of(name, path, known, package):
    """The :class:`Import` edges of module ``name`` (source ``path``) to the
    modules ``known``; a ``rigidkit`` import that names no known module is
    an error."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]  # the package relative imports start from
    edges, aliases, unknown = [], {}, []

    def resolve(node):
        if node.level:  # level 1 is the package itself, 2 its parent, ...
            base = here[: len(here) - node.level + 1]
            return ".".join(base + ([node.module] if node.module else []))
        return node.module

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == package or a.name.startswith(package + "."):
                    if a.name not in known:
                        unknown.append((node.lineno, a.name))
                        continue
                    edges.append(Import(name, node.lineno, a.name))
                    # "import rigidkit.a.b" binds "rigidkit"; "... as x" binds the module itself
                    if a.asname:
                        aliases[a.asname] = a.name
                    else:
                        aliases[package] = package
        elif isinstance(node, ast.ImportFrom):
            mod = resolve(node)
            if mod is None or not (mod == package or mod.startswith(package + ".")):
                continue
            if mod not in known:
                unknown.append((node.lineno, mod))
                continue
            private = []
            for a in node.names:
                sub = f"{mod}.{a.name}"
                if sub in known:  # a module: "from . import _dispatch"
                    edges.append(Import(name, node.lineno, sub))
                    aliases[a.asname or a.name] = sub
                elif _is_private(a.name):
                    private.append(a.name)
            if private or any(f"{mod}.{a.name}" not in known for a in node.names):
                edges.append(Import(name, node.lineno, mod, private))
    for node in ast.walk(tree):  # private attributes of imported modules: _mx._tol
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and aliases.get(node.value.id):
            mod = aliases[node.value.id]
            if _is_private(node.attr) and f"{mod}.{node.attr}" not in known:
                edges.append(Import(name, node.lineno, mod, [node.attr]))
    return edges, unknown


def layer_of(module, layers):
    """The index of ``module``'s layer, or None if it has none."""
    best, depth = None, -1
    for i, layer in enumerate(layers):
        for entry in layer:
            if entry == module:
                return i
            if entry.endswith(".*") and module.startswith(entry[:-1]) and entry.count(".") > depth:
                best, depth = i, entry.count(".")
    return best


def cycles(graph):
    """The strongly connected components of ``graph`` (``{node: set of
    nodes}``) with more than one node, or a node importing itself; each as a
    sorted list (Tarjan's algorithm, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1 or v in graph.get(v, ()):
                        out.append(sorted(comp))
    return out


def describe_cycle(comp, graph, layers, package, where):
    """One line for the strongly connected ``comp``: a shortest cycle in it,
    and the edges in it that do not go down a layer (every cycle has one: a
    sideways edge between modules of one layer, or an upward one, which
    rule (b) names as well), one of which has to go."""
    inside = set(comp)

    def rank(m):
        r = layer_of(m, layers)
        return -1 if r is None else r

    def path(a, b):  # the shortest path a -> ... -> b inside comp (breadth first)
        prev, todo = {a: None}, [a]
        for u in todo:
            for w in sorted(graph[u] & inside):
                if w not in prev:
                    prev[w] = u
                    todo.append(w)
        out = [b]
        while out[-1] != a:
            out.append(prev[out[-1]])
        return out[::-1]

    cut = [(u, v) for u in comp for v in sorted(graph[u] & inside) if rank(v) >= rank(u)]
    u, v = cut[0]
    cycle = [u, *path(v, u)]
    lines = ", ".join(where[e] for e in zip(cycle, cycle[1:]))
    cuts = ", ".join(f"{a} -> {b} ({where[a, b]})" for a, b in cut)
    return f"{len(comp)} modules in a cycle, e.g. {' -> '.join(cycle)} [{lines}]; the edges that do not go down: {cuts}"


def violations(root, package="rigidkit", layers=LAYERS):
    """Every breach of the rules in the package at ``root``, as lines of
    text grouped by rule (an empty dict when there is none)."""
    paths = modules_of(root, package)
    known = set(paths) | extension_modules(root, package)
    found = {"unknown import": [], "no layer": [], "(a) cycle": [], "(b) upward": [], "(c) private": []}
    edges = []
    for name, path in paths.items():
        e, unknown = imports_of(name, path, known, package)
        edges += e
        found["unknown import"] += [f"{path}:{n}: {name} imports {mod}, which is not a module" for n, mod in unknown]
    for name in sorted(known):
        if layer_of(name, layers) is None:
            found["no layer"].append(f"{name} is in no layer of LAYERS")
    graph = {m: set() for m in known}
    for e in edges:
        if e.target != e.source:
            graph[e.source].add(e.target)
    where = {}  # (source, target) -> the first line of source that imports target
    for e in sorted(edges, key=lambda e: e.line):
        where.setdefault((e.source, e.target), e.where(paths))
    for comp in cycles(graph):
        found["(a) cycle"].append(describe_cycle(comp, graph, layers, package, where))
    for e in edges:
        a, b = layer_of(e.source, layers), layer_of(e.target, layers)
        if a is not None and b is not None and b > a:
            found["(b) upward"].append(f"{e.where(paths)}: {e.source} (layer {a}) imports {e.target} (layer {b})")
        for n in e.private:
            found["(c) private"].append(f"{e.where(paths)}: {e.source} uses {e.target}.{n}")
    return {k: sorted(set(v)) for k, v in found.items() if v}


def _report(found):
    return "\n".join(f"{rule}:\n  " + "\n  ".join(lines) for rule, lines in found.items())


def test_import_structure():
    """rigidkit has no import cycle, no upward import and no module using a
    private name of another (the module docstring's rules (a)-(c))."""
    found = violations(PACKAGE)
    assert not found, "\n" + _report(found)


def test_the_layers_place_every_module_once():
    """Every module of the package (and the compiled one) is in a layer, and
    no entry of LAYERS is written twice."""
    entries = [entry for layer in LAYERS for entry in layer]
    assert len(entries) == len(set(entries))
    paths = modules_of(PACKAGE, "rigidkit")
    known = set(paths) | extension_modules(PACKAGE, "rigidkit")
    assert "rigidkit._kernels._gufuncs" in known and "rigidkit.frame_graph" in known
    assert [m for m in sorted(known) if layer_of(m, LAYERS) is None] == []


# -- the checker fires: one small package per rule ------------------------------

_TOY_LAYERS = [["toy._low"], ["toy.mid", "toy.side"], ["toy.high", "toy.sub", "toy.sub.*"], ["toy"]]
_TOY = {
    "__init__.py": "from .high import top\n",
    "_low.py": "def shared():\n    return 1\n\n\ndef _own():\n    return 2\n",
    "mid.py": "from ._low import shared\n",
    "side.py": "from . import mid\n",
    "high.py": "from . import mid as _m\nfrom ._low import shared\n\n\ndef top():\n    return shared()\n",
    "sub/__init__.py": "",
    "sub/deep.py": "from .._low import shared\nfrom ..mid import shared as again\n",
}


def _toy(tmp_path, **changes):
    root = tmp_path / "toy"
    root.mkdir(parents=True)
    for name, text in {**_TOY, **changes}.items():
        (root / name).parent.mkdir(exist_ok=True)
        (root / name).write_text(textwrap.dedent(text))
    return violations(root, "toy", _TOY_LAYERS)


def test_the_toy_package_is_clean(tmp_path):
    assert _toy(tmp_path) == {}


def test_a_cycle_through_a_function_level_import_is_found(tmp_path):
    # mid and side are one layer, so only rule (a) can catch this
    found = _toy(tmp_path, **{"mid.py": "from ._low import shared\n\n\ndef f():\n    from .side import x\n"})
    assert list(found) == ["(a) cycle"] and "toy.mid -> toy.side -> toy.mid" in found["(a) cycle"][0]


def test_an_upward_import_is_found(tmp_path):
    found = _toy(tmp_path, **{"side.py": "import toy.high\n"})  # high does not import side: no cycle
    assert list(found) == ["(b) upward"] and "toy.side (layer 1) imports toy.high (layer 2)" in found["(b) upward"][0]


@pytest.mark.parametrize(
    "code, name",
    [
        ("from ._low import _own\n", "toy._low._own"),  # imported from a private module: still its own
        ("from . import _low\n\n\ndef f():\n    return _low._own()\n", "toy._low._own"),  # read as an attribute
        ("import toy._low as low\n\n\ndef f():\n    return low._own\n", "toy._low._own"),
    ],
)
def test_a_private_name_of_another_module_is_found(tmp_path, code, name):
    found = _toy(tmp_path, **{"mid.py": code})
    assert list(found) == ["(c) private"] and found["(c) private"][0].endswith(f"uses {name}")


def test_relative_imports_from_a_subpackage_resolve(tmp_path):
    """``from .._low import _own`` in toy/sub/deep.py is toy._low's name;
    ``from .sub import deep`` in toy/mid.py is an import of toy.sub.deep."""
    found = _toy(tmp_path, **{"sub/deep.py": "from .._low import _own\n"})
    assert list(found) == ["(c) private"] and found["(c) private"][0].endswith("uses toy._low._own")
    found = _toy(tmp_path / "again", **{"mid.py": "from .sub import deep\n"})  # deep imports mid
    assert list(found) == ["(a) cycle", "(b) upward"]
    assert "toy.mid (layer 1) imports toy.sub.deep (layer 2)" in found["(b) upward"][0]


def test_a_module_without_a_layer_and_an_import_of_no_module_are_found(tmp_path):
    found = _toy(tmp_path, **{"extra.py": "from .nowhere import x\n"})
    assert set(found) == {"no layer", "unknown import"}


# -- the former module ------------------------------------------------------------


def test_rigidkit_frames_still_holds_its_five_names():
    """``rigidkit.frames``, where these names lived before the split,
    re-exports them: code that imports them from there, the exceptions'
    names in tracebacks (``rigidkit.frames.FrameMismatchError``, as the docs
    print them) and pickles written before the split keep working."""
    import pickle  # noqa: PLC0415 - only this test imports the package

    import rigidkit as rk  # noqa: PLC0415
    import rigidkit.frames as old  # noqa: PLC0415

    assert old.__all__[:5] == ["FrameMismatchError", "FrameGraphError", "FrameGraph", "Vector", "Point"]
    errors = ["UnknownFrameError", "NoPathError", "ExtrapolationError", "NotRigidError", "LoopError"]  # issue 15
    assert old.__all__[5:] == errors
    assert all(getattr(old, n) is getattr(rk, n) for n in old.__all__)
    assert rk.FrameMismatchError.__module__ == rk.FrameGraphError.__module__ == "rigidkit.frames"
    assert all(getattr(rk, n).__module__ == "rigidkit.frames" and issubclass(getattr(rk, n), rk.FrameGraphError) for n in errors)
    err = pickle.loads(pickle.dumps(rk.FrameMismatchError("frames differ")))
    assert type(err) is rk.FrameMismatchError and str(err) == "frames differ"
    v = rk.Vector([1.0, 2.0, 3.0], frame="A")
    text = pickle.dumps(v, protocol=0)  # the text protocol: the class is named in plain words
    assert b"rigidkit.vectors\nVector\n" in text
    w = pickle.loads(text.replace(b"rigidkit.vectors\nVector\n", b"rigidkit.frames\nVector\n"))  # as written before
    assert type(w) is rk.Vector and w.frame == "A" and w.coords.tolist() == [1.0, 2.0, 3.0]
