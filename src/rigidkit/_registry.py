"""One row per public gufunc-backed function: the one place that says which
gufunc (radian and degree variants) and which :mod:`rigidkit._xp` function
compute it, what its array arguments are (name, kind, core shape), which
scalar inputs the function fills in after them (``seq``, ``tol``, ``eps``),
its keyword options, and the reasons a bad element is named by.

Everything else is derived from a row:

- the public wrapper (the ``def`` in its family module, with its numpydoc
  docstring) takes its gufunc and ``_xp`` function from the row
  (``r.uf``/``r.xp``, ``r.uf_deg``/``r.xp_deg``) and, when a kernel flagged
  an element, calls :meth:`Row.invalid`, which names it;
- :func:`describe` gives :mod:`rigidkit._dispatch` and :mod:`rigidkit._errors`
  the public name and argument names behind a gufunc;
- :func:`checked` (applied to every wrapper at import) checks the docstring's
  ``Signature:`` line, the positional parameters and the keyword options
  against the row and its gufunc, and each operand kind's core shape against
  the gufunc's signature: a second, different copy cannot be imported;
- the test tables (tests/test_shapes.py, tests/test_errors.py,
  tests/test_backends.py) iterate :data:`ROWS`.

The validation of a flagged element follows from the operand kinds, in four
steps, the first reason found being raised:

1. each operand in order: ``quat`` NaN/inf then the zero quaternion;
   ``cyl``/``sph`` NaN/inf then a negative radius; any other kind NaN/inf;
2. where the function fills in a ``tol``: each ``rot`` operand must be a
   rotation and each ``tf`` a transform (without a ``tol``, as for
   :func:`rigidkit.matrix_mul`, they are plain algebra: finite only);
3. the row's own reasons (overflow checks), in order;
4. an ``axis`` with an ``angle``: a zero axis with a non-zero angle.

Examples
--------
>>> from rigidkit import _registry
>>> r = _registry.ROWS["quat_apply"]
>>> r.uf.signature, [(o.name, o.kind, o.core) for o in r.operands]
('(4),(3)->(3)', [('q_AB', 'quat', (4,)), ('v_B', 'vec', (3,))])
>>> _registry.describe(r.uf)
('quat_apply', (('q_AB', (4,)), ('v_B', (3,))))
"""

from __future__ import annotations

import inspect
import re
from typing import NamedTuple

import numpy as np

from . import _errors, _xp
from ._kernels import _gufuncs as _gu

__all__ = ["KIND_CORE", "Operand", "Row", "ROWS", "describe", "checked", "core_shapes"]

# Operand kinds and their core shapes.
KIND_CORE = {
    "quat": (4,),  # (w, x, y, z), any finite non-zero norm
    "rot": (3, 3),  # a rotation matrix (checked as one where the function takes a tol)
    "mat": (3, 3),  # any 3×3 matrix
    "vec": (3,),  # a vector, point or rotation vector; Euler angles (α, β, γ)
    "axis": (3,),  # a rotation axis, any finite non-zero length (zero only with angle 0)
    "angle": (),  # an angle (radians, or degrees in a _deg variant)
    "scalar": (),  # another real number per element (slerp's t)
    "cyl": (3,),  # cylindrical (r, θ, h), r ≥ 0
    "sph": (3,),  # spherical (r, θ, φ), r ≥ 0
    "tf": (4, 4),  # a homogeneous transform (checked as one where the function takes a tol)
    "twist": (6,),  # a twist (ω, v)
}

# The scalar inputs a function fills in after its operands.
FILLED = ("seq", "tol")


def core_shapes(signature):
    """``([input cores], [output cores])`` of a gufunc signature, each a tuple of ints."""
    ins, outs = signature.split("->")

    def cores(s):
        return [tuple(int(d) for d in c.split(",")) if c else () for c in re.findall(r"\(([^)]*)\)", s)]

    return cores(ins), cores(outs)


class Operand(NamedTuple):
    """A positional array argument of a public function."""

    name: str
    kind: str
    core: tuple


class Row:
    """One public gufunc-backed function (see the module docstring)."""

    __slots__ = (
        "name", "uf", "xp", "uf_deg", "xp_deg", "operands", "filled", "options", "reasons", "predicate", "fields",
        "outputs",
    )  # fmt: skip

    def __init__(
        self, name, uf, xp, operands, *, filled=(), options=(), reasons=(), deg=None, predicate=False, fields=()
    ):
        self.name = name
        self.uf, self.xp = uf, xp
        self.uf_deg, self.xp_deg = deg if deg is not None else (None, None)
        self.filled = tuple(filled)
        self.options = tuple(options)
        self.reasons = tuple(reasons)
        self.predicate = predicate  # is_rotation, is_transform: a test of the gufunc's deviation, never raises
        # The names of a named tuple the function returns, one per entry of
        # the last axis of the gufunc's one output (orthonormality: error, det).
        self.fields = tuple(fields)
        ins, outs = core_shapes(uf.signature)
        if len(ins) != len(operands) + len(self.filled):
            raise ImportError(f"rigidkit registry: {name}: {uf.__name__}{uf.signature} has {len(ins)} inputs")
        self.operands = tuple(Operand(n, k, core) for (n, k), core in zip(operands, ins))
        for o in self.operands:
            if KIND_CORE[o.kind] != o.core:
                raise ImportError(f"rigidkit registry: {name}: {o.name} of kind {o.kind} has core {o.core}")
        if any(core != () for core in ins[len(operands) :]) or not set(self.filled) <= set(FILLED):
            raise ImportError(f"rigidkit registry: {name}: the filled-in inputs {self.filled} are not scalars")
        if self.uf_deg is not None and self.uf_deg.signature != uf.signature:
            raise ImportError(f"rigidkit registry: {name}: the degree variant's signature differs")
        self.outputs = tuple(outs)
        if self.fields and (len(outs) != 1 or outs[0][-1:] != (len(self.fields),)):
            raise ImportError(f"rigidkit registry: {name}: {len(self.fields)} fields need one output of last core size so")

    def variants(self):
        """``[(gufunc, _xp function, degrees)]``: the radian one, and the degree one if any."""
        out = [(self.uf, self.xp, False)]
        if self.uf_deg is not None:
            out.append((self.uf_deg, self.xp_deg, True))
        return out

    def invalid(self, uf, args, tol=None):
        """Raise the ValueError that names why a kernel flagged an element of
        the call ``uf(*args, <filled-in inputs>)`` (``args``: the operands as
        the function was given them; ``tol``: the tolerance it used)."""
        f = self.name
        ops = list(zip(self.operands, args))
        reasons = []
        for o, a in ops:  # 1. each operand
            if o.kind == "quat":
                reasons.append(lambda o=o, a=a: _errors.check_quat(f, o.name, a))
            else:
                reasons.append(lambda o=o, a=a: _errors.check_finite(f, o.name, a, len(o.core)))
                if o.kind in ("cyl", "sph"):
                    reasons.append(lambda o=o, a=a: _errors.negative_component(f, o.name, a, 0, "r"))
        if "tol" in self.filled:  # 2. membership, at the tolerance
            for o, a in ops:
                if o.kind == "rot":
                    reasons.append(lambda o=o, a=a: _errors.check_rotation(f, o.name, a, tol))
                elif o.kind == "tf":
                    reasons.append(lambda o=o, a=a: _errors.check_transform(f, o.name, a, tol))
        reasons += [lambda r=r: r(f, uf, args, tol) for r in self.reasons]  # 3. the row's own
        kinds = [o.kind for o in self.operands]
        if "axis" in kinds and "angle" in kinds:  # 4. a zero axis
            angle, axis = args[kinds.index("angle")], args[kinds.index("axis")]
            reasons.append(lambda: _errors.zero_axis(f, angle, axis))
        _errors.raise_invalid(f, *reasons)

    def __repr__(self):
        return f"<registry row {self.name}: {self.uf.__name__}{self.uf.signature}>"


# --------------------------------------------------------------------------
# The reasons of step 3 (error path only): (func, uf, args, tol) -> error or None.
# --------------------------------------------------------------------------


def _product(M, X):
    """The reason M X (functions of the operands) overflows."""
    return lambda f, uf, args, tol: _errors.product_overflows(f, args, M(*args), X(*args))


def _linear(i, core_ndim):
    """The reason uf(*args) overflows, linear in args[i]."""
    return lambda f, uf, args, tol: _errors.linear_overflows(f, uf, args, i, core_ndim)


def _norm(name, n, label):
    return lambda f, uf, args, tol: _errors.norm_overflows(f, name, args[0], n, label)


def _rotvec_norm(f, uf, args, tol):
    return ValueError(f"{f}: the norm of rotvec overflows")


def _transform_exp_overflows(f, uf, args, tol):
    (xi,) = args
    # θ = |ω| must be a finite double (float32 input is computed in double)
    err = _errors.norm_overflows(f, "xi", np.asarray(xi).astype(np.float64), 3, "the norm of its rotation part xi[..., :3]")
    if err is not None:
        return err
    # p = V(ω) v, linear in v; R depends on ω alone
    return _errors.linear_overflows(f, _errors.with_twist_omega(xi), (np.asarray(xi)[..., 3:],), 0, 1, _errors.translation)


def _transform_log_overflows(f, uf, args, tol):
    (T_AB,) = args
    # v = V⁻¹ p, linear in p; ω depends on R alone
    return _errors.linear_overflows(
        f, lambda p: _gu.transform_log(_errors.with_translation(T_AB, p), tol), (_errors.translation(T_AB),), 0, 1,
        lambda xi: xi[..., 3:],
    )


def _elementary_xp(axis, degrees):
    def elementary(angle):
        return _xp.matrices.elementary(angle, axis, degrees)

    return elementary


def _swap(M):
    return np.swapaxes(M, -1, -2)


_xm, _xq, _xa, _xe, _xc, _xpp = _xp.matrices, _xp.quaternions, _xp.axis_angle, _xp.euler, _xp.coordinates, _xp.poses
_DEG, _TOL = ("degrees",), ("tol",)

_ROWS = [
    # matrices
    *(
        Row(f"rot{a}", getattr(_gu, f"rot{a}"), _elementary_xp(a, False), [("angle", "angle")], options=_DEG,
            deg=(getattr(_gu, f"rot{a}_deg"), _elementary_xp(a, True)))
        for a in "xyz"
    ),
    Row("matrix_mul", _gu.matrix_mul, _xm.matrix_mul, [("R_AB", "rot"), ("R_BC", "rot")],
        reasons=[_product(lambda A, B: A, lambda A, B: B)]),
    Row("matrix_inv", _gu.matrix_inv, _xm.matrix_inv, [("R_AB", "rot")], filled=_TOL, options=_TOL),
    Row("matrix_apply", _gu.matrix_apply, _xm.matrix_apply, [("R_AB", "rot"), ("v_B", "vec")],
        reasons=[_product(lambda R, v: R, lambda R, v: v)]),
    Row("skew", _gu.skew, _xm.skew, [("v", "vec")]),
    Row("vee", _gu.vee, _xm.vee, [("S", "mat")]),
    Row("is_rotation", _gu.rotation_deviation, _xm.rotation_deviation, [("R", "rot")], options=_TOL, predicate=True),
    Row("orthonormality", _gu.orthonormality, _xm.orthonormality, [("R", "mat")], fields=("error", "det")),
    # quaternions
    Row("matrix_from_quat", _gu.matrix_from_quat, _xq.matrix_from_quat, [("q_AB", "quat")]),
    Row("quat_from_matrix", _gu.quat_from_matrix, _xq.quat_from_matrix, [("R_AB", "rot")], filled=_TOL, options=_TOL),
    Row("quat_mul", _gu.quat_mul, _xq.quat_mul, [("p", "quat"), ("q", "quat")]),
    Row("quat_conj", _gu.quat_conj, _xq.quat_conj, [("q", "quat")]),
    Row("quat_inv", _gu.quat_inv, _xq.quat_inv, [("q", "quat")],
        reasons=[lambda f, uf, args, tol: _errors.inverse_overflows(f, "q", args[0])]),
    Row("quat_normalize", _gu.quat_normalize, _xq.quat_normalize, [("q", "quat")]),
    Row("quat_canonical", _gu.quat_canonical, _xq.quat_canonical, [("q", "quat")]),
    Row("quat_from_xyzw", _gu.quat_from_xyzw, _xq.quat_from_xyzw, [("q_xyzw", "quat")]),
    Row("quat_to_xyzw", _gu.quat_to_xyzw, _xq.quat_to_xyzw, [("q", "quat")]),
    Row("quat_apply", _gu.quat_apply, _xq.quat_apply, [("q_AB", "quat"), ("v_B", "vec")], reasons=[_linear(1, 1)]),
    Row("quat_from_axis_angle", _gu.quat_from_axis_angle, _xq.quat_from_axis_angle, [("angle", "angle"), ("axis", "axis")],
        options=_DEG, deg=(_gu.quat_from_axis_angle_deg, _xq.quat_from_axis_angle_deg)),
    Row("slerp", _gu.slerp, _xq.slerp, [("q0", "quat"), ("q1", "quat"), ("t", "scalar")],
        reasons=[lambda f, uf, args, tol: _errors.slerp_angle_overflows(f, *args)]),
    # coordinates
    Row("cylindrical_from_cartesian", _gu.cylindrical_from_cartesian, _xc.cylindrical_from_cartesian, [("p", "vec")],
        options=("degrees", "return_status"), reasons=[_norm("p", 2, "r = |(x, y)|")],
        deg=(_gu.cylindrical_from_cartesian_deg, _xc.cylindrical_from_cartesian_deg)),
    Row("cartesian_from_cylindrical", _gu.cartesian_from_cylindrical, _xc.cartesian_from_cylindrical, [("c", "cyl")],
        options=_DEG, deg=(_gu.cartesian_from_cylindrical_deg, _xc.cartesian_from_cylindrical_deg)),
    Row("spherical_from_cartesian", _gu.spherical_from_cartesian, _xc.spherical_from_cartesian, [("p", "vec")],
        options=("degrees", "return_status"), reasons=[_norm("p", 3, "r = |p|")],
        deg=(_gu.spherical_from_cartesian_deg, _xc.spherical_from_cartesian_deg)),
    Row("cartesian_from_spherical", _gu.cartesian_from_spherical, _xc.cartesian_from_spherical, [("s", "sph")],
        options=_DEG, deg=(_gu.cartesian_from_spherical_deg, _xc.cartesian_from_spherical_deg)),
    # axis-angle and rotation vectors
    Row("matrix_from_axis_angle", _gu.matrix_from_axis_angle, _xa.matrix_from_axis_angle, [("angle", "angle"), ("axis", "axis")],
        options=_DEG, deg=(_gu.matrix_from_axis_angle_deg, _xa.matrix_from_axis_angle_deg)),
    Row("axis_angle_apply", _gu.axis_angle_apply, _xa.axis_angle_apply, [("angle", "angle"), ("axis", "axis"), ("v", "vec")],
        options=_DEG, reasons=[_linear(2, 1)], deg=(_gu.axis_angle_apply_deg, _xa.axis_angle_apply_deg)),
    Row("axis_angle_from_matrix", _gu.axis_angle_from_matrix, _xa.axis_angle_from_matrix, [("R_AB", "rot")], filled=_TOL,
        options=("degrees", "tol"), deg=(_gu.axis_angle_from_matrix_deg, _xa.axis_angle_from_matrix_deg)),
    Row("axis_angle_solutions", _gu.axis_angle_solutions, _xa.axis_angle_solutions, [("R_AB", "rot")], filled=_TOL,
        options=("degrees", "tol"), deg=(_gu.axis_angle_solutions_deg, _xa.axis_angle_solutions_deg)),
    Row("axis_angle_from_quat", _gu.axis_angle_from_quat, _xa.axis_angle_from_quat, [("q_AB", "quat")],
        options=_DEG, deg=(_gu.axis_angle_from_quat_deg, _xa.axis_angle_from_quat_deg)),
    Row("matrix_from_rotvec", _gu.matrix_from_rotvec, _xa.matrix_from_rotvec, [("rotvec", "vec")],
        options=_DEG, reasons=[_rotvec_norm], deg=(_gu.matrix_from_rotvec_deg, _xa.matrix_from_rotvec_deg)),
    Row("rotvec_from_matrix", _gu.rotvec_from_matrix, _xa.rotvec_from_matrix, [("R_AB", "rot")], filled=_TOL,
        options=("degrees", "tol"), deg=(_gu.rotvec_from_matrix_deg, _xa.rotvec_from_matrix_deg)),
    Row("quat_from_rotvec", _gu.quat_from_rotvec, _xa.quat_from_rotvec, [("rotvec", "vec")],
        options=_DEG, reasons=[_rotvec_norm], deg=(_gu.quat_from_rotvec_deg, _xa.quat_from_rotvec_deg)),
    Row("rotvec_from_quat", _gu.rotvec_from_quat, _xa.rotvec_from_quat, [("q_AB", "quat")],
        options=_DEG, deg=(_gu.rotvec_from_quat_deg, _xa.rotvec_from_quat_deg)),
    # Euler angles (the sequence is the positional argument after the operand)
    Row("matrix_from_euler", _gu.matrix_from_euler, _xe.matrix_from_euler, [("angles", "vec")], filled=("seq",),
        options=_DEG, deg=(_gu.matrix_from_euler_deg, _xe.matrix_from_euler_deg)),
    Row("quat_from_euler", _gu.quat_from_euler, _xe.quat_from_euler, [("angles", "vec")], filled=("seq",),
        options=_DEG, deg=(_gu.quat_from_euler_deg, _xe.quat_from_euler_deg)),
    Row("euler_from_matrix", _gu.euler_from_matrix, _xe.euler_from_matrix, [("R_AB", "rot")], filled=("seq", "tol"),
        options=("degrees", "tol"), deg=(_gu.euler_from_matrix_deg, _xe.euler_from_matrix_deg)),
    Row("euler_from_quat", _gu.euler_from_quat, _xe.euler_from_quat, [("q_AB", "quat")], filled=("seq",),
        options=_DEG, deg=(_gu.euler_from_quat_deg, _xe.euler_from_quat_deg)),
    Row("euler_solutions", _gu.euler_solutions, _xe.euler_solutions, [("R_AB", "rot")], filled=("seq", "tol"),
        options=("degrees", "tol"), deg=(_gu.euler_solutions_deg, _xe.euler_solutions_deg)),
    # poses
    Row("transform_from", _gu.transform_from, _xpp.transform_from, [("R_AB", "rot"), ("p_AB", "vec")], filled=_TOL, options=_TOL),
    Row("transform_parts", _gu.transform_parts, _xpp.transform_parts, [("T_AB", "tf")], filled=_TOL, options=_TOL),
    Row("is_transform", _gu.transform_deviation, _xpp.transform_deviation, [("T", "tf")], options=_TOL, predicate=True),
    Row("transform_mul", _gu.transform_mul, _xpp.transform_mul, [("T_AB", "tf"), ("T_BC", "tf")],
        # T_AC's top rows: T_AB's top rows times T_BC with its last row (0, 0, 0, 1)
        reasons=[_product(lambda A, B: _errors.top_rows(A), lambda A, B: _errors.homogeneous(B))]),
    Row("transform_inv", _gu.transform_inv, _xpp.transform_inv, [("T_AB", "tf")], filled=_TOL, options=_TOL,
        # −Rᵀp (Rᵀ is copied and cannot overflow)
        reasons=[_product(lambda T: _swap(_errors.rotation_block(T)), lambda T: _errors.translation(T))]),
    Row("transform_apply", _gu.transform_apply, _xpp.transform_apply, [("T_AB", "tf"), ("p_B", "vec")],
        # R p + t = T_AB's top rows times (p, 1)
        reasons=[_product(lambda T, p: _errors.top_rows(T), lambda T, p: _errors.homogeneous_point(p))]),
    Row("transform_exp", _gu.transform_exp, _xpp.transform_exp, [("xi", "twist")], reasons=[_transform_exp_overflows]),
    Row("transform_log", _gu.transform_log, _xpp.transform_log, [("T_AB", "tf")], filled=_TOL, options=_TOL,
        reasons=[_transform_log_overflows]),
    # issue 14 (mrp): modified Rodrigues parameters and powers
    Row("mrp_from_quat", _gu.mrp_from_quat, _xq.mrp_from_quat, [("q_AB", "quat")]),
    Row("shadow_mrp_from_quat", _gu.shadow_mrp_from_quat, _xq.shadow_mrp_from_quat, [("q_AB", "quat")],
        reasons=[lambda f, uf, args, tol: _errors.shadow_mrp_unbounded(f, args[0])]),
    Row("quat_from_mrp", _gu.quat_from_mrp, _xq.quat_from_mrp, [("p", "vec")]),
    Row("quat_pow", _gu.quat_pow, _xq.quat_pow, [("q", "quat"), ("t", "scalar")],
        reasons=[lambda f, uf, args, tol: _errors.pow_angle_overflows(f, *args)]),
]  # fmt: skip

#: name -> Row, in the order above.
ROWS = {r.name: r for r in _ROWS}
if len(ROWS) != len(_ROWS):  # pragma: no cover - a row written twice
    raise ImportError("rigidkit registry: a public function has two rows")

# A gufunc may be behind two public functions (is_rotation tests the
# deviation a public orthonormality would return): the pair (gufunc, _xp
# function) a wrapper passes to _dispatch.call names its row, so each of two
# such rows needs its own _xp function object (e.g. functools.partial(f)).
_BY_GUFUNC = {}  # gufunc name -> the first row that uses it
_BY_CALL = {}  # (gufunc, _xp function) -> row
for _r in _ROWS:
    for _uf, _xpf, _ in _r.variants():
        _BY_GUFUNC.setdefault(_uf.__name__, _r)
        if (_uf, _xpf) in _BY_CALL:  # pragma: no cover - a row written so
            raise ImportError(
                f"rigidkit registry: {_r.name} and {_BY_CALL[_uf, _xpf].name} call {_uf.__name__} with the same _xp "
                "function: give one its own function object (functools.partial(f)), so that errors name the right one"
            )
        _BY_CALL[_uf, _xpf] = _r
del _r, _uf, _xpf


def describe(uf, xpf=None):
    """``(public name, operands)`` of the call of gufunc ``uf`` (with the
    ``_xp`` function ``xpf``, which tells apart two public functions behind
    one gufunc): the public function and, per input, ``(argument name, core
    shape)``; the scalar inputs the function fills in (a tolerance, a
    sequence code) have the name None: they are never shown."""
    r = _BY_CALL.get((uf, xpf)) or _BY_GUFUNC.get(uf.__name__)
    ins, _ = core_shapes(uf.signature)
    if r is None:  # pragma: no cover - a gufunc without a row (test_shapes checks that there is none)
        return uf.__name__, tuple((f"argument {i + 1}", core) for i, core in enumerate(ins))
    names = [o.name for o in r.operands] + [None] * len(r.filled)
    return r.name, tuple(zip(names, ins))


_SIGNATURE_LINE = re.compile(r"^\s*Signature:\s*(\S+)\s*$", re.MULTILINE)


def checked(func):
    """``func``, the public wrapper of the row of its name, unchanged, after
    checking it against the row: one ``Signature:`` line in its docstring,
    equal to the gufunc's signature; its positional parameters the operands'
    names (then ``seq`` where the row fills one in); its keyword-only
    parameters the row's options.  Raises ImportError otherwise."""
    r = ROWS[func.__name__]
    sigs = _SIGNATURE_LINE.findall(func.__doc__ or "")
    if not r.predicate and sigs != [r.uf.signature]:
        raise ImportError(f"rigidkit: {func.__name__}'s docstring says Signature: {sigs}; its gufunc has {r.uf.signature}")
    params = inspect.signature(func).parameters.values()
    positional = [p.name for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    keywords = tuple(p.name for p in params if p.kind is p.KEYWORD_ONLY)
    want = [o.name for o in r.operands] + (["seq"] if "seq" in r.filled else [])
    if positional != want or sorted(keywords) != sorted(r.options):
        raise ImportError(f"rigidkit: {func.__name__}{inspect.signature(func)} does not match its registry row")
    return func


def _check_complete():
    """Every gufunc of the compiled module has a row (but the test-only
    ``_test_*`` of gu_testing.cpp, for tests/test_trig.py)."""
    names = {n for n in dir(_gu) if isinstance(getattr(_gu, n), np.ufunc) and not n.startswith("_test_")}
    missing = names - set(_BY_GUFUNC)
    if missing:  # pragma: no cover
        raise ImportError(f"rigidkit registry: gufuncs without a row: {sorted(missing)}")


_check_complete()
