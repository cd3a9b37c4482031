"""The ``rigidkit`` command line.

``rigidkit convert`` turns one rotation, given in any representation, into
every other one, with the whole solution set of each inverse problem and its
status; with ``--from``/``--to`` it converts a file (or stdin) of rotations,
one per line.  Run ``rigidkit convert --help`` for the options.

The CLI formats; the library computes.  Every conversion and every measure
of the input is a call to rigidkit's public API; what the CLI adds is the
report.  Each measure it prints about the input (|q|, max |RᵀR − I|, det,
the distance to the nearest rotation) is the input's own, computed from the
input scaled by a power of two where float64 cannot hold it, so that it is
true for entries near 1e308 and 1e-308 too (``text.pow2_split``).  Errors
in the input are one line on stderr, ``rigidkit: error: ...``, and exit
status 2; a traceback means a bug in rigidkit.

The modules: :mod:`.forms` (the input forms, one :data:`FORMS` row each: how
many numbers, what they are, how the report names them, how they become
rotations), :mod:`.report` (one conversion), :mod:`.batch` (a file of
rotations), :mod:`.text` (numbers in and out) and :mod:`.parser` (the options
and :func:`main`).
"""

from .batch import MAX_LINE
from .forms import FORMS, Form
from .parser import main
from .text import CLIError

__all__ = ["main", "CLIError", "FORMS", "Form", "MAX_LINE"]
