"""Curve-driven editing from Python against the driver's `lapdeform curve` and the session's
invariants: the rest curve returns the rest shape, a retargeting is its frames' single poses on
one factorisation, and bad input raises ValueError with the library's one-line message."""
import ast
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lapdeform

ROOT = Path(__file__).resolve().parents[2]
CURVES = ROOT / "docs" / "data" / "curves"
TAIL = [170, 2724]   # the creature's tail, root to tip (docs/gallery.md)

# Positions are compared relative to the rest mesh's bounding-box diagonal.
EXACT = 1e-12      # two computations of the same solve
SOLVE = 1e-9       # a solve against an analytic answer (the rest shape)


def diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def far(A, B):
    return float(np.abs(np.asarray(A) - np.asarray(B)).max())


@pytest.fixture(scope="module")
def creature():
    return lapdeform.read_mesh(str(ROOT / "meshes" / "creature.obj"))


@pytest.fixture(scope="module")
def tail(creature):
    V, F, _ = creature
    return lapdeform.curve_from_waypoints(V, F, TAIL)


@pytest.fixture(scope="module")
def session(creature, tail):
    V, F, groups = creature
    return lapdeform.CurveDeformer(V, F, [tail], fixed=groups["body"], view="side")


def run_driver(driver, *arguments):
    subprocess.run([str(driver), "curve", str(ROOT / "meshes" / "creature.obj"), *map(str, arguments), "-q"],
                   check=True)


def test_waypoints_give_a_path_over_the_edges(creature, tail):
    V, F, _ = creature
    assert tail.dtype == np.int32 and tail[0] == TAIL[0] and tail[-1] == TAIL[-1]
    assert len(set(tail.tolist())) == len(tail)
    edges = {frozenset(e) for f in F.tolist() for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    assert all(frozenset(pair) in edges for pair in zip(tail[:-1], tail[1:]))
    # A path curve is a valid ids curve, and reads back from an ids file as the driver reads it.
    assert np.array_equal(lapdeform.curve_from_ids(V, F, tail), tail)


@pytest.mark.parametrize("flags, keywords", [
    ([], {}),
    (["--interp", "blend", "--scale", "clamped:0.8,1.2", "--constraints", "hard"],
     {"interp": "blend", "scale": "clamped:0.8,1.2", "constraints": "hard"}),
])
def test_the_tail_curl_equals_the_driver(creature, tail, driver, tmp_path, flags, keywords):
    V, F, groups = creature
    target = CURVES / "curl.txt"
    out, report = tmp_path / "curled.obj", tmp_path / "curled.json"
    run_driver(driver, "-o", out, "--curve", "path:170,2724", "--view", "side", "--target", target,
               "--fixed", "group:body", "--report", report, *flags)
    session = lapdeform.CurveDeformer(V, F, [tail], fixed=groups["body"], view="side", **keywords)
    pose = session.pose([lapdeform.read_polyline(str(target))], full=True)
    expected, _, _ = lapdeform.read_mesh(str(out))
    assert far(pose.positions, expected) < EXACT * diagonal(V)
    recorded = json.loads(report.read_text())
    assert recorded["curve"] == tail.tolist()
    assert recorded["frames"][0]["max_error"] == pytest.approx(pose.max_error, rel=1e-9)
    assert recorded["frames"][0]["rms_error"] == pytest.approx(pose.rms_error, rel=1e-9)
    distances = np.linalg.norm(pose.positions[tail] - pose.targets, axis=1)
    assert distances.max() == pytest.approx(pose.max_error, rel=1e-12)
    assert np.sqrt(np.mean(distances ** 2)) == pytest.approx(pose.rms_error, rel=1e-12)
    if keywords.get("constraints") == "hard":
        assert pose.max_error < SOLVE * diagonal(V)


def test_the_wag_retargeting_equals_the_drivers_frames(creature, tail, driver, tmp_path):
    V, F, groups = creature
    frames = sorted((CURVES / "wag").iterdir())
    run_driver(driver, "-o", tmp_path / "wag.obj", "--curve", "path:170,2724", "--view", "top",
               "--target", CURVES / "wag", "--fixed", "group:body")
    session = lapdeform.CurveDeformer(V, F, [tail], fixed=groups["body"], view="top")
    targets = [[lapdeform.read_polyline(str(f))] for f in frames]
    poses = session.retarget(targets)
    assert len(poses) == len(frames) == 12
    for k, X in enumerate(poses):
        expected, _, _ = lapdeform.read_mesh(str(tmp_path / f"wag_{k:03d}.obj"))
        assert far(X, expected) < EXACT * diagonal(V), k
    assert session.factorizations == 1 and session.poses == 12


def test_retarget_frame_k_is_a_single_pose_of_frame_k(creature, tail):
    V, F, groups = creature
    frames = [[lapdeform.read_polyline(str(f))] for f in sorted((CURVES / "wag").iterdir())][:4]
    session = lapdeform.CurveDeformer(V, F, [tail], fixed=groups["body"], view="top")
    poses = session.retarget(frames, full=True)
    for k, frame in enumerate(frames):
        single = lapdeform.curve_deform(V, F, [tail], frame, fixed=groups["body"], view="top", full=True)
        assert far(poses[k].positions, single.positions) < EXACT * diagonal(V), k
        assert far(poses[k].targets, single.targets) == 0.0
        assert far(session.pose(frame), single.positions) < EXACT * diagonal(V), k
    # One factorisation for the retargeting and every later pose.
    assert session.factorizations == 1 and session.poses == 2 * len(frames)
    # match="vertices": each frame is one point per curve vertex, posed as pose_points poses it.
    points = [[poses[k].targets] for k in range(len(frames))]
    by_points = session.retarget(points, match="vertices")
    for k, frame in enumerate(points):
        assert far(by_points[k], session.pose_points(frame)) == 0.0, k
    with pytest.raises(ValueError, match=r"match 'nearest': expected arc-length\|vertices"):
        session.retarget(points, match="nearest")


def test_a_target_equal_to_the_rest_curve_returns_the_rest_shape(creature, tail, session):
    V, F, groups = creature
    rest = V[tail]
    assert far(session.pose([rest]), V) < SOLVE * diagonal(V)
    # The rest curve as the side view sees it: x y with y up and x to the right, -z from +x.
    assert far(session.pose([np.c_[-rest[:, 2], rest[:, 1]]]), V) < SOLVE * diagonal(V)
    assert far(session.pose_points([rest]), V) < SOLVE * diagonal(V)
    # A view given as (azimuth, elevation) is the named one.
    by_angles = lapdeform.CurveDeformer(V, F, [tail], fixed=groups["body"], view=(90, 0))
    assert far(by_angles.pose([np.c_[-rest[:, 2], rest[:, 1]]]), V) < SOLVE * diagonal(V)


def test_the_curve_targets_lift_a_2d_target_to_the_curves_depth(creature, tail):
    V, _, _ = creature
    rest = V[tail]
    q = lapdeform.curve_targets(rest, np.c_[-rest[:, 2], rest[:, 1]], view="side")
    assert far(q, rest) < SOLVE * diagonal(V)
    s = lapdeform.arc_lengths(rest)
    assert s[0] == 0.0 and np.all(np.diff(s) > 0)
    assert far(lapdeform.resample_by_arc_length(rest, s.tolist()), rest) < SOLVE * diagonal(V)


def test_a_stroke_picks_what_the_driver_picks(creature, tail, driver, tmp_path):
    V, F, groups = creature
    rest = V[tail]
    stroke = np.c_[-rest[:, 2], rest[:, 1]]   # along the tail, seen from the side
    path = tmp_path / "stroke.txt"
    np.savetxt(path, stroke, fmt="%.17g")
    report = tmp_path / "stroke.json"
    run_driver(driver, "-o", tmp_path / "out.obj", "--curve", f"stroke:{path}", "--view", "side",
               "--target", CURVES / "curl.txt", "--fixed", "group:body", "--report", report)
    picked = lapdeform.curve_from_stroke(V, F, lapdeform.read_polyline(str(path)), view="side")
    assert picked.tolist() == json.loads(report.read_text())["curve"]
    visible = lapdeform.visible_vertices(V, F, view="side")
    assert visible.dtype == np.bool_ and visible[picked].all()
    band = lapdeform.curve_from_stroke(V, F, stroke, view="side", stroke_pick="band")
    assert len(band) >= len(picked) and visible[band].all()


def one_line_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern) as error:
        call()
    assert "\n" not in str(error.value)
    return str(error.value)


def test_bad_input_raises_value_error_with_one_line(creature, tail, session):
    V, F, groups = creature
    target = lapdeform.read_polyline(str(CURVES / "curl.txt"))
    one_line_value_error(lambda: session.pose([target[:1]]), "at least 2 points")
    nan = target.copy()
    nan[3, 1] = np.nan
    one_line_value_error(lambda: session.pose([nan]), "target point 3 is not finite")
    one_line_value_error(lambda: session.pose([target, target]), "2 targets")
    one_line_value_error(lambda: session.retarget([[target], [target[:1]]]), r"^frames\[1\]: ")
    one_line_value_error(lambda: session.pose([target[:, :1]]), r"targets\[0\]: expected shape")
    one_line_value_error(lambda: session.pose(target), r"\[target\] for one curve")
    one_line_value_error(lambda: lapdeform.CurveDeformer(V, F, tail), r"\[ids\] for one curve")
    one_line_value_error(lambda: lapdeform.curve_from_ids(V, F, [tail[0], len(V)]), "out of range")
    one_line_value_error(lambda: lapdeform.CurveDeformer(V, F, [[0, len(V)]]), "out of range")
    one_line_value_error(lambda: lapdeform.curve_from_ids(V, F, [0, 5]), "share no edge|no edge")
    one_line_value_error(lambda: lapdeform.curve_from_waypoints(V, F, [TAIL[0]]), "at least 2 waypoints")
    far_away = np.array([[1e4, 1e4], [1e4 + 1, 1e4]])
    one_line_value_error(lambda: lapdeform.curve_from_stroke(V, F, far_away), "picks 0 visible vertices")
    one_line_value_error(lambda: lapdeform.CurveDeformer(V, F, [tail], scale="clamped:2,1"), "scale")
    one_line_value_error(lambda: lapdeform.CurveDeformer(V, F, [tail], view="below"), "^view: ")
    one_line_value_error(lambda: lapdeform.CurveDeformer(V, F, [tail], weight="cotan"), "unknown option 'weight'")
    one_line_value_error(lambda: lapdeform.curve_from_stroke(V, F, far_away, stroke_pick="wide"),
                         r"stroke_pick 'wide': expected thin\|band")
    with pytest.raises(OSError, match="no-such.txt"):
        lapdeform.read_polyline("no-such.txt")


def stub_tree():
    stub = Path(lapdeform.__file__).with_name("_lapdeform.pyi").read_text(encoding="utf-8")
    return ast.parse(stub)


def stub_parameters(function):
    a = function.args
    return [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs] + (["**"] if a.kwarg else [])


def bound_parameters(function):
    """The parameter names of a pybind11 function, from the signature its docstring starts with."""
    signature = function.__doc__.splitlines()[0]
    inside = signature[signature.index("(") + 1:signature.rindex(") ->")]
    names, depth, current = [], 0, ""
    for c in inside + ",":
        if c in "[(":
            depth += 1
        elif c in "])":
            depth -= 1
        if c == "," and depth == 0:
            names.append(current.strip())
            current = ""
        else:
            current += c
    words = [n.split(":")[0].split("=")[0].strip() for n in names if n.strip() != "*"]
    return ["**" if w.startswith("**") else w for w in words]


CURVE_FUNCTIONS = ["read_polyline", "read_curve_ids", "curve_from_ids", "curve_from_waypoints",
                   "curve_from_stroke", "visible_vertices", "arc_lengths", "resample_by_arc_length",
                   "curve_targets", "curve_deform"]


def test_the_stub_declares_the_curve_api_as_bound():
    body = stub_tree().body
    functions = {n.name: n for n in body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in body if isinstance(n, ast.ClassDef)}
    for name in CURVE_FUNCTIONS:
        assert stub_parameters(functions[name]) == bound_parameters(getattr(lapdeform, name)), name
    methods = {n.name: n for n in classes["CurveDeformer"].body if isinstance(n, ast.FunctionDef)}
    for name in ("__init__", "set_curves", "pose", "pose_points", "retarget", "set_view", "set_refinement"):
        assert stub_parameters(methods[name]) == bound_parameters(getattr(lapdeform.CurveDeformer, name)), name
    for cls in ("CurveDeformer", "CurvePose"):
        properties = {n.name for n in classes[cls].body if isinstance(n, ast.FunctionDef)
                      and any(isinstance(d, ast.Name) and d.id == "property" for d in n.decorator_list)}
        bound = {k for k, v in vars(getattr(lapdeform, cls)).items() if isinstance(v, property)}
        assert properties == bound, cls
    # stroke_pick's Literal is the library's names (its refusal lists them).
    pick = next(p for p in functions["curve_from_stroke"].args.kwonlyargs if p.arg == "stroke_pick")
    message = one_line_value_error(lambda: lapdeform.curve_from_stroke(
        np.eye(3), [[0, 1, 2]], [[0, 0], [1, 1]], stroke_pick="?"), "expected")
    assert [v.value for v in pick.annotation.slice.elts] == message.split("expected ")[1].split("|")


def python_blocks(markdown):
    return re.findall(r"```python\n(.*?)```", markdown, re.S)


def test_the_docs_curve_example_runs_as_shown(tmp_path):
    docs = (ROOT / "docs" / "python.md").read_text(encoding="utf-8")
    example = next(b for b in python_blocks(docs) if "CurveDeformer" in b)
    (tmp_path / "meshes").symlink_to(ROOT / "meshes")
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "data").symlink_to(ROOT / "docs" / "data")
    (tmp_path / "example.py").write_text(example, encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(Path(lapdeform.__file__).resolve().parents[1]))
    subprocess.run([sys.executable, "example.py"], cwd=tmp_path, env=env, check=True)
    V, F, _ = lapdeform.read_mesh(str(ROOT / "meshes" / "creature.obj"))
    curled, F2, _ = lapdeform.read_mesh(str(tmp_path / "creature_tail_curled.ply"))
    assert curled.shape == V.shape and np.array_equal(F, F2)
    assert far(curled, V) > 0.01 * diagonal(V)
