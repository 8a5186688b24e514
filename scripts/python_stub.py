"""Writes the type stub _lapdeform.pyi from the option table, so that an editor completes every
option keyword with its type. The build runs it after building the module (python/CMakeLists.txt):

    PYTHONPATH=build/python /usr/bin/python3 scripts/python_stub.py build/python/lapdeform/_lapdeform.pyi
"""
import sys

import lapdeform

TYPES = {"switch": "bool", "real": "float", "integer": "int", "falloff": "str"}


def option_type(option):
    if option["kind"] == "choice":
        return "Literal[" + ", ".join(f'"{c}"' for c in option["choices"]) + "]"
    return TYPES[option["kind"]]


def keywords():
    return "".join(
        f"    {o['key']}: {option_type(o)}\n"
        for o in lapdeform.options() if o["key"] != "preset")


def stub():
    k = keywords()
    return f'''"""Type stubs of lapdeform._lapdeform, written by scripts/python_stub.py from the option table."""
from typing import Any, Literal, Optional, Sequence, Tuple, TypedDict, Union, overload

import numpy as np
import numpy.typing as npt
from typing_extensions import Unpack

Vertices = Union[str, npt.ArrayLike, None]
Rotation = Union[str, Tuple[str, float], Tuple[Sequence[float], float], None]
Pivot = Union[Literal["origin", "centroid"], Sequence[float]]
Preset = Optional[Literal["report"]]
View = Union[str, Tuple[float, float], None]
Polylines = Sequence[npt.ArrayLike]

class Options(TypedDict, total=False):
    """The deformation options, each a keyword of deform, strength_field and Deformer."""
{k}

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
    translate: Union[str, Sequence[float], None] = None,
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
def compare(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    handle: Vertices,
    *,
    fixed: Vertices = None,
    roi: Vertices = None,
    rotate: Rotation = None,
    pivot: Pivot = "origin",
    translate: Union[str, Sequence[float], None] = None,
    schemes: Sequence[Options],
    agreement: float = 1e-3,
    weight_factor: float = 10.0,
    timed_poses: int = 5,
) -> list[dict[str, Any]]: ...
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
    def deform(self, *, rotate: Rotation = None, pivot: Pivot = "origin", translate: Union[str, Sequence[float], None] = None) -> npt.NDArray[np.float64]: ...
    def deform_with(self, transforms: npt.ArrayLike, handle_targets: npt.ArrayLike, fixed_targets: Optional[npt.ArrayLike] = None) -> npt.NDArray[np.float64]: ...
    def measure(self, deformed: npt.ArrayLike, targets: npt.ArrayLike) -> dict[str, Any]: ...
    @property
    def strength(self) -> npt.NDArray[np.float64]: ...
    @property
    def handle(self) -> npt.NDArray[np.int32]: ...
    @property
    def fixed(self) -> npt.NDArray[np.int32]: ...
    @property
    def unknowns(self) -> int: ...

def read_polyline(path: str) -> npt.NDArray[np.float64]: ...
def read_curve_ids(path: str) -> npt.NDArray[np.int32]: ...
def curve_from_ids(V: npt.ArrayLike, F: npt.ArrayLike, ids: npt.ArrayLike, *, adjacency: Literal["path", "sequence"] = "path") -> npt.NDArray[np.int32]: ...
def curve_from_waypoints(V: npt.ArrayLike, F: npt.ArrayLike, waypoints: npt.ArrayLike) -> npt.NDArray[np.int32]: ...
def curve_from_stroke(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    stroke: npt.ArrayLike,
    *,
    view: View = None,
    stroke_radius: float = 0.0,
    stroke_pick: Literal["thin", "band"] = "thin",
) -> npt.NDArray[np.int32]: ...
def visible_vertices(V: npt.ArrayLike, F: npt.ArrayLike, *, view: View = None) -> npt.NDArray[np.bool_]: ...
def arc_lengths(polyline: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
def resample_by_arc_length(polyline: npt.ArrayLike, s: Sequence[float]) -> npt.NDArray[np.float64]: ...
def curve_targets(rest: npt.ArrayLike, target: npt.ArrayLike, *, view: View = None) -> npt.NDArray[np.float64]: ...
@overload
def curve_deform(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    curves: Sequence[npt.ArrayLike],
    targets: Polylines,
    *,
    fixed: Vertices = None,
    view: View = None,
    scale: str = "on",
    preset: Preset = None,
    full: Literal[False] = False,
    **options: Unpack[Options],
) -> npt.NDArray[np.float64]: ...
@overload
def curve_deform(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    curves: Sequence[npt.ArrayLike],
    targets: Polylines,
    *,
    fixed: Vertices = None,
    view: View = None,
    scale: str = "on",
    preset: Preset = None,
    full: Literal[True],
    **options: Unpack[Options],
) -> CurvePose: ...

class CurvePose:
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def targets(self) -> npt.NDArray[np.float64]: ...
    @property
    def max_error(self) -> float: ...
    @property
    def rms_error(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def volume_solves(self) -> int: ...

class CurveDeformer:
    def __init__(
        self,
        V: npt.ArrayLike,
        F: npt.ArrayLike,
        curves: Sequence[npt.ArrayLike],
        *,
        fixed: Vertices = None,
        view: View = None,
        scale: str = "on",
        preset: Preset = None,
        **options: Unpack[Options],
    ) -> None: ...
    def set_curves(self, curves: Sequence[npt.ArrayLike], fixed: Vertices = None) -> None: ...
    @overload
    def pose(self, targets: Polylines, *, full: Literal[False] = False) -> npt.NDArray[np.float64]: ...
    @overload
    def pose(self, targets: Polylines, *, full: Literal[True]) -> CurvePose: ...
    @overload
    def pose_points(self, points: Polylines, *, full: Literal[False] = False) -> npt.NDArray[np.float64]: ...
    @overload
    def pose_points(self, points: Polylines, *, full: Literal[True]) -> CurvePose: ...
    @overload
    def retarget(self, frames: Sequence[Polylines], *, match: Literal["arc-length", "vertices"] = "arc-length", full: Literal[False] = False) -> list[npt.NDArray[np.float64]]: ...
    @overload
    def retarget(self, frames: Sequence[Polylines], *, match: Literal["arc-length", "vertices"] = "arc-length", full: Literal[True]) -> list[CurvePose]: ...
    def set_view(self, view: View) -> None: ...
    def set_refinement(self, iterations: int, tolerance: float) -> None: ...
    @property
    def curves(self) -> list[npt.NDArray[np.int32]]: ...
    @property
    def fixed(self) -> npt.NDArray[np.int32]: ...
    @property
    def strength(self) -> npt.NDArray[np.float64]: ...
    @property
    def unknowns(self) -> int: ...
    @property
    def factorizations(self) -> int: ...
    @property
    def poses(self) -> int: ...
'''


if __name__ == "__main__":
    text = stub()
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w", encoding="utf-8") as out:
            out.write(text)
    else:
        sys.stdout.write(text)
