"""The Python module against the library's mathematics and the driver's results."""
import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lapdeform

# Positions are compared relative to the rest mesh's bounding-box diagonal.
EXACT = 1e-12      # two computations of the same solve
SOLVE = 1e-9       # a solve against an analytic answer


def diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def far(A, B):
    return float(np.abs(A - B).max())


@pytest.fixture
def bar(meshes):
    return lapdeform.read_mesh(str(meshes / "bar.obj"))


def test_read_mesh_gives_arrays_and_groups(bar):
    V, F, groups = bar
    assert V.dtype == np.float64 and V.shape[1] == 3
    assert F.dtype == np.int32 and F.shape[1] == 3
    assert F.min() == 0 and F.max() == len(V) - 1
    assert set(groups) == {"left_end", "right_end", "middle"}
    assert all(np.all(np.diff(ids) > 0) for ids in groups.values())


def test_write_then_read_returns_the_same_arrays(bar, tmp_path):
    V, F, _ = bar
    path = tmp_path / "bar.ply"
    lapdeform.write_mesh(str(path), V, F)
    V2, F2, groups = lapdeform.read_mesh(str(path))
    assert np.array_equal(V, V2) and np.array_equal(F, F2) and groups == {}


def test_identity_pose_returns_the_input(bar):
    V, F, groups = bar
    for preset in (None, "report"):
        X = lapdeform.deform(V, F, groups["right_end"], fixed=groups["left_end"], preset=preset)
        assert far(X, V) < SOLVE * diagonal(V)


def test_translating_every_constraint_translates_the_mesh(bar):
    V, F, groups = bar
    t = np.array([0.5, -2.0, 1.0])
    X = lapdeform.deform(V, F, np.arange(len(V)), translate=t, weights="uniform")
    assert far(X, V + t) < SOLVE * diagonal(V)


def test_a_rigid_motion_of_the_whole_mesh_is_reproduced(bar):
    V, F, groups = bar
    angle = np.radians(30.0)
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    pivot = np.array([1.0, 2.0, 3.0])
    X = lapdeform.deform(V, F, "all", rotate=((0, 0, 1), 30.0), pivot=pivot, constraints="hard")
    assert far(X, (V - pivot) @ R.T + pivot) < SOLVE * diagonal(V)
    assert far(lapdeform.deform(V, F, "all", rotate="z:30", pivot="1,2,3", constraints="hard"), X) == 0.0


def test_a_session_poses_as_fresh_calls_do(bar):
    V, F, groups = bar
    session = lapdeform.Deformer(V, F, interp="slerp", distance="geodesic")
    session.set_constraints(groups["right_end"], fixed=groups["left_end"])
    session.deform(rotate=("z", 10), pivot="centroid")
    second = session.deform(rotate=("z", 40), pivot="centroid")
    fresh = lapdeform.deform(V, F, groups["right_end"], fixed=groups["left_end"], rotate="z:40",
                             pivot="centroid", interp="slerp", distance="geodesic")
    assert far(second, fresh) < EXACT * diagonal(V)
    assert session.unknowns == len(V)
    assert session.measure(second, second[session.handle]) == lapdeform.measure(
        V, F, second, session.handle, second[session.handle])
    with pytest.raises(ValueError, match="rotation_tolerance: needs rotation_iterations"):
        lapdeform.Deformer(V, F, rotation_tolerance=0.1)
    with pytest.raises(ValueError, match="unknown option 'weight'; did you mean 'weights'"):
        lapdeform.Deformer(V, F, weight="cotan")
    assert np.all((session.strength >= 0) & (session.strength <= 1))


def test_float32_and_strided_arrays_give_the_float64_result(bar):
    V, F, groups = bar
    V32 = V.astype(np.float32)
    reference = lapdeform.deform(V32.astype(np.float64), F, groups["right_end"], rotate=("x", 20))
    assert far(lapdeform.deform(V32, F, groups["right_end"], rotate=("x", 20)), reference) == 0.0
    expected = lapdeform.deform(V, F, groups["right_end"], rotate=("x", 20))
    for layout in (np.asfortranarray(V), np.repeat(V, 2, axis=0)[::2]):
        assert not layout.flags.c_contiguous
        X = lapdeform.deform(layout, F.astype(np.int64), groups["right_end"], rotate=("x", 20))
        assert far(X, expected) == 0.0


@pytest.mark.parametrize("change, message", [
    (lambda V, F: (V, np.vstack([F, [[0, 1, len(V)]]])), "outside"),
    (lambda V, F: (np.vstack([V[:-1], [[np.nan, 0, 0]]]), F), "NaN"),
    (lambda V, F: (V[:, :2], F), "shape (n, 3)"),
    (lambda V, F: (V, F.astype(np.float64)), "integers"),
])
def test_bad_arrays_raise_value_error(bar, change, message):
    V, F, groups = bar
    V2, F2 = change(V, F)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        lapdeform.deform(V2, F2, groups["right_end"])


def test_bad_options_and_selections_raise_value_error(bar):
    V, F, groups = bar
    with pytest.raises(ValueError, match="handle is empty"):
        lapdeform.deform(V, F, np.array([], dtype=int))
    with pytest.raises(ValueError, match="weights"):
        lapdeform.deform(V, F, groups["right_end"], weights="cotangent-ish")
    with pytest.raises(ValueError, match="unknown option 'weight'"):
        lapdeform.deform(V, F, groups["right_end"], weight="cotan")
    with pytest.raises(ValueError, match="handle_weight"):
        lapdeform.deform(V, F, groups["right_end"], handle_weight=1e12)
    with pytest.raises(OSError, match="no-such.obj"):
        lapdeform.read_mesh("no-such.obj")


def test_options_are_the_driver_table(bar):
    table = {o["key"]: o for o in lapdeform.options()}
    assert table["weights"]["flag"] == "--weights"
    assert table["weights"]["default"] == "cotan"
    assert "uniform" in table["weights"]["choices"]
    assert table["preserve_volume"]["kind"] == "switch"


def test_the_report_edit_equals_the_driver(shared_mesh, driver, tmp_path):
    tiger = shared_mesh("tiger.obj")
    out = tmp_path / "raised.obj"
    subprocess.run([str(driver), "deform", str(tiger), "-o", str(out), "--handle", "group:object11",
                    "--rotate", "x:15", "--preset", "report", "-q"], check=True)
    V, F, groups = lapdeform.read_mesh(str(tiger))
    X = lapdeform.deform(V, F, groups["object11"], rotate=("x", 15), preset="report")
    expected, _, _ = lapdeform.read_mesh(str(out))
    assert far(X, expected) < EXACT * diagonal(V)


def test_the_stub_types_every_option():
    stub = Path(lapdeform.__file__).with_name("_lapdeform.pyi").read_text(encoding="utf-8")
    options = ast.parse(stub).body
    typed = next(node for node in options if isinstance(node, ast.ClassDef) and node.name == "Options")
    annotations = {statement.target.id: statement.annotation
                   for statement in typed.body if isinstance(statement, ast.AnnAssign)}
    table = [o for o in lapdeform.options() if o["key"] != "preset"]
    assert list(annotations) == [o["key"] for o in table]
    scalar = {"switch": "bool", "real": "float", "integer": "int", "falloff": "str"}
    for o in table:
        annotation = annotations[o["key"]]
        if o["kind"] == "choice":
            # Literal["a", "b", ...]: exactly the values the option takes, in the table's order.
            assert isinstance(annotation, ast.Subscript) and annotation.value.id == "Literal", o["key"]
            values = annotation.slice.elts if isinstance(annotation.slice, ast.Tuple) else [annotation.slice]
            assert [v.value for v in values] == o["choices"], o["key"]
        else:
            assert isinstance(annotation, ast.Name) and annotation.id == scalar[o["kind"]], o["key"]


def test_the_readme_example_runs_as_shown(tmp_path):
    root = Path(__file__).resolve().parents[2]
    example = (root / "examples" / "raise_head.py").read_text(encoding="utf-8")
    assert "```python\n" + example + "```" in (root / "README.md").read_text(encoding="utf-8"), \
        "paste examples/raise_head.py into README.md"
    (tmp_path / "meshes").symlink_to(root / "meshes")
    # The example imports the lapdeform these tests import, wherever it is installed.
    env = dict(os.environ, PYTHONPATH=str(Path(lapdeform.__file__).resolve().parents[1]))
    run = subprocess.run([sys.executable, str(root / "examples" / "raise_head.py")], cwd=tmp_path,
                         env=env, capture_output=True, text=True, check=True)
    volume_ratio = float(run.stdout)
    assert 0.9 < volume_ratio < 1.1
    V, F, _ = lapdeform.read_mesh(str(tmp_path / "creature_raised.ply"))
    assert V.shape == (5762, 3)


def test_compare_measures_every_scheme_as_the_session_does(bar):
    V, F, groups = bar
    schemes = [{"weights": "uniform"}, {"weights": "cotan", "interp": "blend"}]
    rows = lapdeform.compare(V, F, groups["right_end"], fixed=groups["left_end"], rotate=("z", 30),
                             pivot="centroid", schemes=schemes, timed_poses=1)
    assert [r["options"]["weights"] for r in rows] == ["uniform", "cotan"]
    assert rows[1]["options"]["interp"] == "blend"
    # The protocol raises both schemes' weights alike until their handle errors agree.
    assert rows[0]["options"]["handle_weight"] == rows[1]["options"]["handle_weight"]
    errors = [r["metrics"]["handle_rms"] for r in rows]
    assert abs(errors[0] - errors[1]) <= 1e-3 * diagonal(V)
    # Each row is what a session with its settled options gives.
    for row, scheme in zip(rows, schemes):
        options = {k: v for k, v in row["options"].items() if k in ("weights", "interp", "handle_weight", "fixed_weight")}
        session = lapdeform.Deformer(V, F, **options)
        session.set_constraints(groups["right_end"], fixed=groups["left_end"])
        X = session.deform(rotate=("z", 30), pivot="centroid")
        c = V[groups["right_end"]].mean(axis=0)
        a = np.radians(30)
        R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        targets = (V[session.handle] - c) @ R.T + c
        assert session.measure(X, targets)["handle_rms"] == pytest.approx(
            row["metrics"]["handle_rms"], rel=1e-9, abs=EXACT * diagonal(V))
    with pytest.raises(ValueError, match="schemes"):
        lapdeform.compare(V, F, groups["right_end"], schemes=["uniform"])


def test_benchmark_counts_its_times_and_ends_on_the_full_transform(bar):
    V, F, groups = bar
    edit = dict(fixed=groups["left_end"], rotate=("z", 30), pivot="centroid")
    result = lapdeform.benchmark(V, F, groups["right_end"], poses=3, repetitions=2, **edit,
                                 weights="cotan")
    assert (result["repetitions"], result["poses"]) == (2, 3)
    assert (result["vertices"], result["faces"]) == (len(V), len(F))
    assert (result["handle_count"], result["fixed_count"]) == (len(groups["right_end"]), len(groups["left_end"]))
    assert result["configuration"]["weights"] == "cotan"
    assert "input" not in result and "arguments" not in result
    t = result["timings_ms"]
    assert set(t) == {"setup", "pose", "setup_median", "setup_min", "setup_max", "pose_median",
                      "pose_min", "pose_max"}
    assert len(t["setup"]) == 2 and len(t["pose"]) == 6
    for name in ("setup", "pose"):
        assert t[name + "_min"] == min(t[name]) and t[name + "_max"] == max(t[name])
        assert t[name + "_min"] <= t[name + "_median"] <= t[name + "_max"]
    m = result["memory_mib"]
    assert set(m) == {"peak_rss", "loaded_rss", "peak_above_loaded"}
    assert m["loaded_rss"] > 0 and m["peak_rss"] >= m["loaded_rss"]
    assert m["peak_above_loaded"] == m["peak_rss"] - m["loaded_rss"]
    # The last pose is the full transform: deform's answer, bit for bit.
    X = lapdeform.deform(V, F, groups["right_end"], **edit, weights="cotan")
    assert far(result["last_pose"], X) == 0.0
    with pytest.raises(ValueError, match="^poses: must be between 1 and 10000$"):
        lapdeform.benchmark(V, F, groups["right_end"], poses=0)
    with pytest.raises(ValueError, match="^repetitions: must be between 1 and 1000$"):
        lapdeform.benchmark(V, F, groups["right_end"], repetitions=1001)


# Run in a child under an address-space limit of what it has mapped once the bar is read, and
# argv[2] MiB more. The factor of this 65k-vertex bar needs about 110 MiB; how much address
# space the system takes before the analysis (threads' stacks and arenas included) depends on
# the machine, so the test tries a range of limits: the low ones fail as they build the system,
# the high ones fit, and those between refuse at the analysis.
_REFUSAL = """
import resource, sys
import lapdeform
V, F, groups = lapdeform.read_mesh(sys.argv[1])
with open("/proc/self/statm") as statm:
    mapped = int(statm.read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (mapped + int(sys.argv[2]) * 2**20, resource.RLIM_INFINITY))
try:
    lapdeform.deform(V, F, "slab:longest,0.9,1", fixed="slab:longest,0,0.1", rotate="z:30")
except MemoryError as e:
    print(e)
"""


def test_a_factor_too_large_names_the_keywords(driver, tmp_path):
    bar = tmp_path / "bar.ply"
    subprocess.run([str(driver), "generate", "bar", "--segments", "400", "--segments-across", "40",
                    "-o", str(bar), "--quiet"], check=True)
    refusals = []
    for extra_mib in range(50, 650, 50):
        child = subprocess.run([sys.executable, "-c", _REFUSAL, str(bar), str(extra_mib)],
                               capture_output=True, text=True, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
        assert child.returncode == 0, child.stderr + child.stdout
        if "needs an estimated" in child.stdout:
            refusals.append(child.stdout.strip())
    assert refusals, "no limit between failing to build and fitting made the analysis refuse"
    for message in refusals:
        assert message.endswith("; it shrinks with constraints='hard' or roi=SEL"), message
        assert "--" not in message, "names a driver flag: " + message


def test_measure_names_the_metrics_as_the_driver_records_them(meshes, driver, tmp_path):
    creature = meshes / "creature.obj"
    report = tmp_path / "report.json"
    subprocess.run([str(driver), "deform", str(creature), "-o", str(tmp_path / "out.obj"), "--handle",
                    "group:head", "--fixed", "group:body", "--rotate", "x:-15", "--report", str(report),
                    "-q"], check=True)
    recorded = json.loads(report.read_text(encoding="utf-8"))["metrics"]
    V, F, groups = lapdeform.read_mesh(str(creature))
    session = lapdeform.Deformer(V, F)
    session.set_constraints(groups["head"], fixed=groups["body"])
    X = session.deform(rotate=("x", -15))
    measured = session.measure(X, X[session.handle])  # the handle's own positions: no error
    assert set(measured) == set(recorded)
    for key, value in recorded.items():
        assert type(measured[key]) is type(value), key  # counts are ints in both
        if not key.startswith("handle_"):
            assert measured[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    assert measured["handle_rms"] == 0.0
