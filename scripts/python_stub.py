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
'''


if __name__ == "__main__":
    text = stub()
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w", encoding="utf-8") as out:
            out.write(text)
    else:
        sys.stdout.write(text)
