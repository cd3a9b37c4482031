"""Batch mode: a file (or stdin) of rotations, one per line, converted in
one vectorised call per step, with every bad row reported by its line
number and the rows that were not exact rotations summarised."""

from __future__ import annotations

import io
import math
import os
import re
import sys
import time

import numpy as np

from .. import (
    Status,
    axis_angle_from_matrix,
    axis_angle_from_quat,
    axis_angle_solutions,
    euler_from_matrix,
    euler_from_quat,
    euler_solutions,
    matrix_from_quat,
    quat_canonical,
    quat_from_matrix,
    rotation_tolerance,
    rotvec_from_matrix,
    rotvec_from_quat,
)
from .forms import FORMS, IDENTITY, interpret, parse_form
from .text import CLIError, PROG, fmt_pow2, fmt_up, largest_pow2, looks_numeric, parse_number


class _Progress:
    """A one-line progress indicator on stderr, drawn only when stderr is a
    terminal and the work has taken more than half a second."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = self.last = time.monotonic()
        self.drawn = False

    def update(self, what, done=None, total=None):
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.start < 0.5 or now - self.last < 0.1:
            return
        self.last = now
        if total:
            frac = min(done / total, 1.0)
            bar = "#" * int(30 * frac)
            text = f"{PROG}: {what} [{bar:<30}] {100 * frac:5.1f}%"
        elif done is not None:
            text = f"{PROG}: {what} {done}"
        else:
            text = f"{PROG}: {what} ..."
        self.stream.write("\r" + text + "\033[K")
        self.stream.flush()
        self.drawn = True

    def done(self):
        if self.drawn:
            self.stream.write("\r\033[K")
            self.stream.flush()
            self.drawn = False


#: The most characters a line of batch input may have (a row of 9 numbers at
#: full precision is under 250): longer lines are bad rows, read and dropped
#: in pieces, so that memory stays bounded whatever the input.
MAX_LINE = 4096


def _lines(stream):
    """(line number, text) for each line of ``stream``; text is None for a
    line longer than :data:`MAX_LINE` (then the second item is its start)."""
    lineno = 0
    while True:
        line = stream.readline(MAX_LINE + 1)
        if not line:
            return
        lineno += 1
        if len(line) > MAX_LINE and not line.endswith("\n"):
            rest = line
            while rest and not rest.endswith("\n"):
                rest = stream.readline(1 << 16)
            yield lineno, None, line
        else:
            yield lineno, line, line


def _read_rows(stream, need, progress, total_bytes, *, header, source):
    """Parse one rotation per line: numbers separated by commas or whitespace;
    blank lines and lines starting with '#' are skipped, and with ``header``
    the first other line.  Returns the line numbers, the data (n, need), a
    dict of row index -> reason for rows that cannot be read, and whether the
    input was comma-separated."""
    lines, texts, bad = [], [], {}
    csv = None
    nbytes = 0
    for lineno, line, start in _lines(stream):
        nbytes += len(start)
        if lineno % 8192 == 0:
            progress.update("reading", nbytes if total_bytes else lineno, total_bytes)
        if lineno == 1:
            start = start.removeprefix("\ufeff")  # a byte-order mark (stdin replaced by a text stream)
            line = line and line.removeprefix("\ufeff")
        if start.lstrip().startswith("#"):
            continue
        if line is not None and not line.strip():
            continue
        if header:
            header = False
            continue
        row = len(texts)
        lines.append(lineno)
        if line is None:
            bad[row] = f"the line is longer than {MAX_LINE} characters (the most a line may have)"
            texts.append(None)
            continue
        text = line.strip()
        texts.append(text)
        if csv is None:
            csv = "," in text
        if row == 0 and all(f and not looks_numeric(f) for f in _fields(text)):
            raise CLIError(f"{source}:{lineno}: {text[:60]!r} is not numbers: a header line? use --header to skip it")
    data = np.zeros((len(texts), need), dtype=np.float64)
    comma = np.array([t is not None and "," in t for t in texts], dtype=bool)
    plain = np.array([t is not None and "," not in t for t in texts], dtype=bool)
    _parse_block(texts, np.flatnonzero(comma), ",", need, data, bad)
    _parse_block(texts, np.flatnonzero(plain), None, need, data, bad)
    return np.array(lines, dtype=np.int64), data, bad, bool(csv)


def _fields(text):
    """The fields of a row: comma-separated if it has a comma, else whitespace-separated."""
    return [f.strip() for f in text.split(",")] if "," in text else text.split()


def _parse_row(text, need):
    """(the numbers, None) of one row, or (None, the reason it cannot be read)."""
    fields = _fields(text)
    if len(fields) != need:
        return None, f"expected {need} numbers, got {len(fields)}"
    try:  # the common case first: plain finite numbers
        xs = [float(f) for f in fields]
        if all(map(math.isfinite, xs)):
            return xs, None
    except ValueError:
        pass
    values = []
    for f in fields:
        x, reason = parse_number(f)
        if reason:
            return None, reason
        values.append(x)
    return values, None


#: Below this many rows, a block that NumPy's reader refuses is read row by row.
_PER_ROW = 16
#: The most rows NumPy's reader is given at once.
_BLOCK = 4096
#: Rows read one by one after a bad row among the first _PER_ROW of a block
#: (where bad rows are that close, one call of NumPy's reader per bad row
#: costs more than reading the rows one by one).
_DENSE = 256


def _parse_block(texts, rows, delimiter, need, data, bad):
    """Read ``texts[i]`` for ``i`` in ``rows`` (all with a comma, delimiter
    ",", or none, delimiter None: whitespace) into ``data[i]``, or the reason
    into ``bad[i]``.

    NumPy's text reader reads the rows a block at a time.  Where it refuses a
    block, the row it names is read on its own (:func:`_parse_row`, whose
    message says what is wrong; with the :data:`_DENSE` rows after it where
    bad rows are close together) and the rows before and after it are
    blocks again; where it names none, the block is halved, and a block of
    at most :data:`_PER_ROW` rows is read row by row, as is a block whose
    rows all have the wrong number of fields.  NumPy's reader reads a subset
    of what :func:`_parse_row` reads (not U+2212, not ``1_000``), to the same
    numbers, and a row it reads with a NaN or inf is read again on its own
    for the message; its naming of a row is only a hint (every row is read
    by one of the two readers either way), so the result does not depend on
    its wording."""
    g = [texts[i] for i in rows]

    def one(k):
        values, reason = _parse_row(g[k], need)
        if reason:
            bad[int(rows[k])] = reason
        else:
            data[rows[k]] = values

    # Blocks of at most _BLOCK rows: NumPy's reader refuses a block only after reading ahead in it.
    stack = [(s, min(s + _BLOCK, len(g))) for s in range(0, len(g), _BLOCK)][::-1]
    while stack:
        s, e = stack.pop()
        if e - s <= _PER_ROW:
            for k in range(s, e):
                one(k)
            continue
        try:
            block = np.loadtxt(g[s:e], dtype=np.float64, delimiter=delimiter, comments=None, ndmin=2)
        except ValueError as err:
            block, at = None, _refused_row(str(err))
        if block is not None and block.shape == (e - s, need):
            ok = np.isfinite(block).all(axis=1)
            data[rows[s:e][ok]] = block[ok]
            for k in s + np.flatnonzero(~ok):  # NaN or inf: the message names the number
                one(k)
        elif block is not None and block.shape[0] == e - s:  # read, every row with the wrong count
            for k in range(s, e):
                one(k)
        elif block is None and at is not None and at < e - s:
            if at < _PER_ROW:  # bad rows close together: the next _DENSE rows one by one
                for k in range(s, min(s + _DENSE, e)):
                    one(k)
                stack.append((min(s + _DENSE, e), e))
            else:
                one(s + at)
                stack += [(s + at + 1, e), (s, s + at)]
        else:
            half = (s + e) // 2
            stack += [(half, e), (s, half)]


def _refused_row(message):
    """The row (0-based) that NumPy's text reader names in ``message``, or None."""
    m = re.search(r"at row (\d+)", message)
    if m is None:
        return None
    if message.startswith("could not convert"):
        return int(m[1])
    if message.startswith("the number of columns changed"):  # counted from 1, the row that differs
        return max(int(m[1]) - 1, 0)
    return None


def _targets(rot, form, seq, degrees):
    """The converted rows (n, k) in ``form`` and the status of each row
    (or None where the target has no singular case)."""
    R = rot.value if rot.kind == "matrix" else None
    q = rot.value if rot.kind == "quat" else None
    if form == "matrix":
        return (R if R is not None else matrix_from_quat(q)).reshape(-1, 9), None
    if form in ("quat-wxyz", "quat-xyzw"):
        out = quat_from_matrix(R) if R is not None else quat_canonical(q)
        return (out if form == "quat-wxyz" else out[:, [1, 2, 3, 0]]), None
    if form in ("axis-angle", "rotvec"):
        status = axis_angle_solutions(R if R is not None else matrix_from_quat(q)).status
        if form == "rotvec":
            return (rotvec_from_matrix(R, degrees=degrees) if R is not None else rotvec_from_quat(q, degrees=degrees)), status
        angle, axis = axis_angle_from_matrix(R, degrees=degrees) if R is not None else axis_angle_from_quat(q, degrees=degrees)
        return np.concatenate([angle[:, None], axis], axis=1), status
    if form == "euler":
        status = euler_solutions(R if R is not None else matrix_from_quat(q), seq).status
        out = euler_from_matrix(R, seq, degrees=degrees) if R is not None else euler_from_quat(q, seq, degrees=degrees)
        return out, status
    raise AssertionError(form)  # pragma: no cover




_MAX_REPORTED = 20
# What happens to a bad row under each --on-error mode, as said on stderr.
_ON_ERROR_WORDS = {"fail": "", "skip": " (skipped)", "nan": " (written as a row of nan)"}


def _report_bad(bad, lines, source, on_error):
    level = "error" if on_error == "fail" else "warning"
    for k, i in enumerate(sorted(bad)):
        if k == _MAX_REPORTED:
            sys.stderr.write(f"{PROG}: {level}: ... and {len(bad) - _MAX_REPORTED} more bad rows\n")
            break
        sys.stderr.write(f"{PROG}: {level}: {source}:{lines[i]}: {bad[i]}{_ON_ERROR_WORDS[on_error]}\n")


def _first_line(mask, lines):
    return int(lines[np.flatnonzero(mask)[0]])



def _batch_notes(rot, good, lines, form_from, to_form, to_seq, status, source, strict):
    """Summary lines (stderr) for rows that were not exact rotations and for
    singular cases of the target: reported, not hidden, but one line each."""
    notes = []
    info = rot.info
    tol = info["tol"]
    exact_tol = min(tol, rotation_tolerance(np.float64))
    fixed = rot.fixed & good
    if fixed.any():
        first, count = _first_line(fixed, lines), int(fixed.sum())
        rows = f"{count} row{'s' if count > 1 else ''}"
        strict_words = (
            f"all within the tolerance {tol:.3g} (--tol), which --strict accepts"
            if strict
            else f"--strict rejects those beyond the tolerance {tol:.3g} (--tol)"
        )
        if form_from == "matrix":
            orth = info["orthonormality_error"][fixed]
            worst_orth = (
                f"up to {fmt_up(float(orth.max()))}"
                if np.isfinite(orth).all()
                else "some > 1.79e+308 (beyond float64's range)"
            )
            k = largest_pow2(info["distance_m"][fixed], info["distance_e"][fixed])
            worst = fmt_pow2(info["distance_m"][fixed][k], info["distance_e"][fixed][k], fmt_up, up=True)
            notes.append(
                f"{rows} not a rotation matrix (max |RᵀR − I| > {exact_tol:.3g}, {worst_orth}) "
                f"(first at {source}:{first}): replaced by the nearest rotation, at Frobenius distance up to "
                f"{worst}; {strict_words}"
            )
        else:
            dev = info["norm_dev"][fixed]
            if np.isfinite(dev).all():
                worst = fmt_up(float(dev.max()))
            else:  # | |q| − 1 | = |q| to 3 digits where |q| is beyond float64's range
                k = largest_pow2(info["norm_m"][fixed], info["norm_e"][fixed])
                worst = fmt_pow2(info["norm_m"][fixed][k], info["norm_e"][fixed][k], fmt_up, up=True)
            notes.append(
                f"{rows} not a unit quaternion (| |q| − 1 | > {exact_tol:.3g}) (first at {source}:{first}): "
                f"normalised, | |q| − 1 | up to {worst}; {strict_words}"
            )
    if status is not None:
        for code, (subject, why) in _STATUS_WORDS.get(to_form, {}).items():
            hit = (status == code) & good
            if hit.any():
                count = int(hit.sum())
                notes.append(
                    f"{count} row{'s' if count > 1 else ''} at {subject.format(seq=to_seq)} "
                    f"(first at {source}:{_first_line(hit, lines)}): {why}"
                )
    for n in notes:
        sys.stderr.write(f"{PROG}: note: {n}\n")


# The singular cases of each target: (what the rows are at, what that means for the row written).
_STATUS_WORDS = {
    "axis-angle": {
        Status.HALF_TURN: (
            "a half turn (θ = π)",
            "(π, r) and (π, −r) are the same rotation; the axis written has its first non-zero component positive",
        ),
        Status.AXIS_UNDEFINED: ("the identity (θ = 0)", "the axis is undefined and written as 0 0 0"),
    },
    "rotvec": {
        Status.HALF_TURN: (
            "a half turn (θ = π)",
            "v and −v are the same rotation; the vector written has its first non-zero component positive",
        ),
    },
    "euler": {
        Status.GIMBAL_LOCK: (
            "gimbal lock in {seq}",
            "only a combination of the first and third angles is determined (see rigidkit convert --euler ... "
            "for which); the row written has the third angle 0",
        ),
    },
}


def _stdin():
    """stdin as text: UTF-8 with an optional byte-order mark, and universal
    newlines (a line ends at \\n, \\r\\n or a lone \\r, as in files)."""
    buf = getattr(sys.stdin, "buffer", None)
    if buf is None:  # stdin replaced by a text stream (embedding, tests)
        return sys.stdin
    return io.TextIOWrapper(buf, encoding="utf-8-sig", newline=None)


def convert_batch(args):
    form_from, seq_from = parse_form(args.from_, "--from")
    if args.to is None:
        raise CLIError("--from needs --to, e.g. --from quat-wxyz --to euler:ZYX")
    form_to, seq_to = parse_form(args.to, "--to")
    need = FORMS[form_from].count
    progress = _Progress()
    path = args.file
    source = "<stdin>" if path in (None, "-") else path
    read = lambda f, size: _read_rows(f, need, progress, size, header=args.header, source=source)  # noqa: E731
    try:
        if path in (None, "-"):
            stream = _stdin()
            try:
                lines, data, bad, csv = read(stream, None)
            finally:
                if stream is not sys.stdin:
                    stream.detach()  # leave sys.stdin's buffer open
        else:
            with open(path, encoding="utf-8-sig") as f:
                lines, data, bad, csv = read(f, os.path.getsize(path))
    except OSError as err:
        raise CLIError(f"cannot read {source}: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise CLIError(f"cannot read {source}: not UTF-8 text") from None
    progress.update("converting")
    for i in bad:  # rows that could not be read: a placeholder that converts (the identity)
        data[i] = IDENTITY[form_from]
    rot = interpret(form_from, seq_from, data, degrees=args.degrees, strict=args.strict, tol=args.tol)
    bad = {**rot.bad, **bad}  # a row that could not be read is reported for that
    rot.bad = bad
    if bad:
        progress.done()
        _report_bad(bad, lines, source, args.on_error)
        if args.on_error == "fail":
            raise SystemExit(2)
        if len(bad) == len(lines):
            raise CLIError(f"all {len(lines)} rows of {source} are bad: nothing written")
    good = np.ones(len(lines), dtype=bool)
    good[list(bad)] = False
    out, status = _targets(rot, form_to, seq_to, args.degrees)
    if args.on_error == "nan":
        out = np.where(good[:, None], out, np.nan)
    else:
        out = out[good]
    sep = "," if csv else " "
    fmt = repr if args.digits is None else f"{{:.{args.digits}g}}".format
    rows = out.tolist()
    text_rows = []
    for k, r in enumerate(rows):
        if k % 8192 == 0:
            progress.update("writing", k, len(rows))
        text_rows.append(sep.join(map(fmt, r)))
    progress.done()
    text = "\n".join(text_rows) + ("\n" if text_rows else "")
    if args.output in (None, "-"):
        sys.stdout.write(text)
    else:
        try:
            with open(args.output, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError as err:
            raise CLIError(f"cannot write {args.output}: {err.strerror or err}") from None
    _batch_notes(rot, good, lines, form_from, form_to, seq_to, status, source, args.strict)
    if bad:
        counts = f"{len(bad)} of {len(lines)} rows"
        done = f"skipped {counts}" if args.on_error == "skip" else f"wrote {counts} as nan"
        sys.stderr.write(f"{PROG}: {done}\n")

