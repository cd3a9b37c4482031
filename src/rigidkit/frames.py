"""The frame-labelled names under their former module name.

``rigidkit.frames`` held the frame labels, Vector and Point, and FrameGraph
until they were split by job: the label checks and what Rotation and Pose
share are in the private ``rigidkit._frames``, :class:`~rigidkit.Vector` and
:class:`~rigidkit.Point` in :mod:`rigidkit.vectors`, and
:class:`~rigidkit.FrameGraph` in :mod:`rigidkit.frame_graph` (above
:mod:`rigidkit.pose`).  This module re-exports the five public names (and
the FrameGraphError subclasses added since), so that
``rigidkit.frames.X`` in user code and in pickles keeps working; the
exceptions keep ``rigidkit.frames`` as their module, the name tracebacks show
(``rigidkit.frames.FrameMismatchError``).  Use ``rigidkit.X``.

It imports from the modules above and nothing imports it but the package
itself: it is a top module, above :mod:`rigidkit.frame_graph`.
"""

from ._frames import FrameMismatchError
from .frame_graph import (
    ExtrapolationError,
    FrameGraph,
    FrameGraphError,
    LoopError,
    NoPathError,
    NotRigidError,
    UnknownFrameError,
)
from .vectors import Point, Vector

__all__ = [
    "FrameMismatchError",
    "FrameGraphError",
    "FrameGraph",
    "Vector",
    "Point",
    # issue 15: the FrameGraphError subclasses, which keep this module's name too
    "UnknownFrameError",
    "NoPathError",
    "ExtrapolationError",
    "NotRigidError",
    "LoopError",
]
