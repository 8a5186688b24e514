"""Type stubs of lapdeform._lapdeform, written by scripts/python_stub.py from the option table."""
from typing import Any, Literal, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt
from typing_extensions import Unpack

Vertices = Union[str, npt.ArrayLike, None]
Rotation = Union[str, Tuple[str, float], Tuple[Sequence[float], float], None]
Pivot = Union[Literal["origin", "centroid"], Sequence[float]]
Preset = Optional[Literal["report"]]

class Options(TypedDict, total=False):
    """The deformation options, each a keyword of deform, strength_field and Deformer."""
    weights: Literal["uniform", "cotan", "mean-value", "intrinsic"]
    normalization: Literal["none", "row"]
    degenerate_triangles: Literal["skip", "error"]
    clamp_negative: bool
    degenerate_tolerance: float
    distance: Literal["hops", "geodesic", "harmonic"]
    falloff: str
    far_region: float
    interp: Literal["blend", "slerp"]
    solver: Literal["auto", "cholesky", "lu", "cholmod", "cholmod-simplicial"]
    ordering: Literal["auto", "amd", "metis"]
    constraints: Literal["soft", "hard"]
    handle_weight: float
    fixed_weight: float
    method: Literal["surface", "vgl"]
    graph_energy: Literal["laplacian", "edges"]
    graph_weight: float
    shell_fraction: float
    inner_fraction: float
    inner_max_offset: float
    outer_fraction: float
    outer_max_offset: float
    offset_slope: float
    offset_steps: int
    step_refinements: int
    lattice_spacing: float
    lattice_budget: float
    lattice_clearance: float
    shell_radius: float
    graph_weights: Literal["inverse-length", "uniform"]
    rotation_iterations: int
    rotation_tolerance: float
    preserve_volume: bool


def read_mesh(path: str) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], dict[str, npt.NDArray[np.int32]]]: ...
def write_mesh(path: str, V: npt.ArrayLike, F: npt.ArrayLike) -> None: ...
def deform(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    handle: Vertices,
    *,
    fixed: Vertices = None,
    roi: Vertices = None,
    rotate: Rotation = None,
    pivot: Pivot = "origin",
    translate: Optional[Sequence[float]] = None,
    preset: Preset = None,
    **options: Unpack[Options],
) -> npt.NDArray[np.float64]: ...
def strength_field(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    handle: Vertices,
    *,
    fixed: Vertices = None,
    preset: Preset = None,
    **options: Unpack[Options],
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def measure(V: npt.ArrayLike, F: npt.ArrayLike, deformed: npt.ArrayLike, handle: Vertices, targets: npt.ArrayLike) -> dict[str, Any]: ...
def options() -> list[dict[str, Any]]: ...

class Deformer:
    def __init__(
        self,
        V: npt.ArrayLike,
        F: npt.ArrayLike,
        *,
        preset: Preset = None,
        **options: Unpack[Options],
    ) -> None: ...
    def set_constraints(self, handle: Vertices, fixed: Vertices = None, roi: Vertices = None) -> None: ...
    def deform(self, *, rotate: Rotation = None, pivot: Pivot = "origin", translate: Optional[Sequence[float]] = None) -> npt.NDArray[np.float64]: ...
    def deform_with(self, transforms: npt.ArrayLike, handle_targets: npt.ArrayLike, fixed_targets: Optional[npt.ArrayLike] = None) -> npt.NDArray[np.float64]: ...
    @property
    def strength(self) -> npt.NDArray[np.float64]: ...
    @property
    def handle(self) -> npt.NDArray[np.int32]: ...
    @property
    def fixed(self) -> npt.NDArray[np.int32]: ...
    @property
    def unknowns(self) -> int: ...
