"""lapdeform: large mesh deformation with Laplacian coordinates, on numpy arrays.

The surface method and the Volumetric Graph Laplacian of Zhou et al. (SIGGRAPH 2005), with the
reproduction report's system (``preset="report"``) beside the paper's choices. Every keyword
option is one of the driver's options, by the same table: ``weights="cotan"``,
``falloff="sigmoid"``, ``interp="blend"``, ``method="vgl"``, ``preserve_volume=True``, … —
``lapdeform.options()`` lists them with their defaults.

    V, F, groups = lapdeform.read_mesh("creature.obj")
    V2 = lapdeform.deform(V, F, groups["head"], rotate=("x", -15), preset="report")
    lapdeform.write_mesh("raised.obj", V2, F)

Curve-driven editing (the driver's ``lapdeform curve``; docs/python.md): a control curve from
``curve_from_ids``, ``curve_from_waypoints`` or ``curve_from_stroke``, driven to target
polylines by a ``CurveDeformer``, which factors once and poses each frame of a retargeting.

``lapdeform.batch(manifest, client=None)`` runs a manifest of edits (the driver's ``lapdeform
batch``) on a dask.distributed cluster, one task per factorisation.

Errors are ``ValueError`` for bad input, ``OSError`` for files, ``ArithmeticError`` when a
factorisation or solve fails, ``MemoryError`` when a factor would not fit (naming the keywords
that shrink it: ``constraints='hard'``, ``roi=``, ``graph_energy='edges'``, a smaller
``shell_vertices``), each with the library's one-line message.
"""

from ._batch import batch
from ._lapdeform import (
    CurveDeformer,
    CurvePose,
    Deformer,
    arc_lengths,
    benchmark,
    compare,
    curve_deform,
    curve_from_ids,
    curve_from_stroke,
    curve_from_waypoints,
    curve_targets,
    deform,
    measure,
    options,
    read_curve_ids,
    read_mesh,
    read_polyline,
    resample_by_arc_length,
    strength_field,
    visible_vertices,
    write_mesh,
)

__all__ = [
    "CurveDeformer",
    "CurvePose",
    "Deformer",
    "arc_lengths",
    "batch",
    "benchmark",
    "compare",
    "curve_deform",
    "curve_from_ids",
    "curve_from_stroke",
    "curve_from_waypoints",
    "curve_targets",
    "deform",
    "measure",
    "options",
    "read_curve_ids",
    "read_mesh",
    "read_polyline",
    "resample_by_arc_length",
    "strength_field",
    "visible_vertices",
    "write_mesh",
]
__version__ = "0.1.0"
