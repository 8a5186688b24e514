"""lapdeform: large mesh deformation with Laplacian coordinates, on numpy arrays.

The surface method and the Volumetric Graph Laplacian of Zhou et al. (SIGGRAPH 2005), with the
reproduction report's system (``preset="report"``) beside the paper's choices. Every keyword
option is one of the driver's options, by the same table: ``weights="cotan"``,
``falloff="sigmoid"``, ``interp="blend"``, ``method="vgl"``, ``preserve_volume=True``, … —
``lapdeform.options()`` lists them with their defaults.

    V, F, groups = lapdeform.read_mesh("creature.obj")
    V2 = lapdeform.deform(V, F, groups["head"], rotate=("x", -15), preset="report")
    lapdeform.write_mesh("raised.obj", V2, F)

``lapdeform.batch(manifest, client=None)`` runs a manifest of edits (the driver's ``lapdeform
batch``) on a dask.distributed cluster, one task per factorisation.

Errors are ``ValueError`` for bad input, ``OSError`` for files, ``ArithmeticError`` when a
factorisation or solve fails, ``MemoryError`` when a factor would not fit (naming the keywords
that shrink it: ``constraints='hard'``, ``roi=``, ``graph_energy='edges'``, a smaller
``shell_vertices``), each with the library's one-line message.
"""

from ._batch import batch
from ._lapdeform import (
    Deformer,
    compare,
    deform,
    measure,
    options,
    read_mesh,
    strength_field,
    write_mesh,
)

__all__ = [
    "Deformer",
    "batch",
    "compare",
    "deform",
    "measure",
    "options",
    "read_mesh",
    "strength_field",
    "write_mesh",
]
__version__ = "0.1.0"
