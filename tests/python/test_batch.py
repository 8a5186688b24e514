"""lapdeform.batch on a LocalCluster of two single-thread workers, against the driver's outputs."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import lapdeform

distributed = pytest.importorskip("distributed")

ROUNDING = 1e-12  # two factorisations' solves of one system, relative to the mesh's diagonal


def diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def far(A, B):
    return float(np.abs(A - B).max())

# Two poses and two option sets of one constraint set on the creature, and one edit of the bar.
EDITS = [
    ("creature.obj", "a.obj", {"handle": "group:head", "fixed": "group:body", "rotate": "x:-15"}),
    ("creature.obj", "b.obj", {"handle": "group:head", "fixed": "group:body", "rotate": "0,1,1:30",
                               "pivot": "centroid", "translate": "0,5,0"}),
    ("creature.obj", "c.obj", {"handle": "group:head", "fixed": "group:body", "rotate": "x:-15",
                               "preset": "report"}),
    ("creature.obj", "d.obj", {"handle": ["group:tail", "group:head"], "weights": "uniform",
                               "handle_weight": 1000, "frames": 3, "rotate": "y:20"}),
    ("bar.obj", "e.ply", {"handle": "group:right_end", "fixed": "group:left_end", "rotate": "z:45",
                          "pivot": "centroid", "preserve_volume": True}),
]


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of two single-thread workers in this process (no process spawning, which a
    sandbox may forbid; the C++ runner releases the GIL, so the two threads run at once)."""
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                       dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def write_manifest(path, edits):
    with open(path, "w") as out:
        for input, output, options in edits:
            out.write(json.dumps({"input": input, "output": output, "options": options}) + "\n")


@pytest.fixture
def folder(tmp_path, meshes):
    for name in ("creature.obj", "bar.obj"):
        shutil.copy(meshes / name, tmp_path / name)
    return tmp_path


def flags(options):
    """A manifest's options as the driver's flags."""
    words = []
    for key, value in options.items():
        for each in value if isinstance(value, list) else [value]:
            flag = "--" + key.replace("_", "-")
            if value is True:
                words.append(flag)
            else:
                words += [flag, str(each)]
    return words


def test_results_are_the_drivers_bytes(client, folder, driver):
    write_manifest(folder / "m.jsonl", EDITS)
    results = lapdeform.batch(folder / "m.jsonl", client)
    assert [r["line"] for r in results] == [1, 2, 3, 4, 5]
    assert [r["status"] for r in results] == ["ok"] * 5, [r.get("error") for r in results]
    # The first two share one factorisation; the preset, another option set and mesh do not.
    assert [r["group_size"] for r in results] == [2, 2, 1, 1, 1]
    assert results[3]["frames"] == [str(folder / f"d_{k:03d}.obj") for k in range(3)]
    assert all(set(r["timings_ms"]) == {"load", "setup", "deform", "write"} for r in results)
    alone = folder / "driver"
    alone.mkdir()
    for input, output, options in EDITS:
        subprocess.run([str(driver), "deform", str(folder / input), "-o", str(alone / output),
                        "--quiet"] + flags(options), check=True)
    # The first edit of a group is the driver's first solve, bit for bit. Later poses of a session
    # solve with the factor's simplicial copy (the solver switches at the second solve), as the
    # driver's own frames do: they agree with a fresh session to rounding.
    firsts = {1, 3, 4, 5}
    for result, (input, output, _) in zip(results, EDITS):
        for written in result.get("frames", [result["output"]]):
            name = os.path.basename(written)
            if result["line"] in firsts:
                assert (alone / name).read_bytes() == (folder / name).read_bytes(), name
            else:
                V = lapdeform.read_mesh(str(folder / input))[0]
                mine = lapdeform.read_mesh(str(folder / name))[0]
                theirs = lapdeform.read_mesh(str(alone / name))[0]
                assert far(mine, theirs) <= ROUNDING * diagonal(V), name


def test_a_failing_edit_is_reported_and_the_others_go_on(client, folder):
    write_manifest(folder / "m.jsonl", [
        ("creature.obj", "ok.obj", {"handle": "group:head", "rotate": "x:10"}),
        ("creature.obj", "bad.obj", {"handle": "group:head", "rotate": "q:10"}),
        ("absent.obj", "none.obj", {"handle": "all"}),
        ("creature.obj", "creature.obj", {"handle": "group:head"}),
        ("creature.obj", "gone.obj", {"handle": "group:nothing"}),
    ])
    with open(folder / "m.jsonl", "a") as out:
        out.write("{not json\n")
    results = lapdeform.batch(folder / "m.jsonl", client)
    assert [r["status"] for r in results] == ["ok"] + ["error"] * 5
    errors = [r.get("error", "") for r in results]
    assert "rotate 'q:10'" in errors[1]
    assert "absent.obj" in errors[2]
    assert "never overwrites" in errors[3]
    assert "handle: " in errors[4]
    assert "not JSON" in errors[5]
    assert not (folder / "none.obj").exists() and not (folder / "gone.obj").exists()


def test_a_rerun_skips_what_is_done(client, folder):
    edits = [("creature.obj", f"{k}.obj", {"handle": "group:tail", "rotate": f"z:{10 * k}"}) for k in range(3)]
    edits.append(("bar.obj", "bar_out.obj", {"handle": "group:right_end", "translate": "0,1,0"}))
    write_manifest(folder / "m.jsonl", edits)
    assert [r["status"] for r in lapdeform.batch(folder / "m.jsonl", client)] == ["ok"] * 4
    first = (folder / "1.obj").stat().st_mtime_ns
    assert [r["status"] for r in lapdeform.batch(folder / "m.jsonl", client)] == ["skipped"] * 4
    assert (folder / "1.obj").stat().st_mtime_ns == first
    # A newer input runs its edits again; an interrupted batch (an output missing) resumes.
    later = (folder / "2.obj").stat().st_mtime_ns + 10**9
    os.utime(folder / "bar.obj", ns=(later, later))
    (folder / "0.obj").unlink()
    assert [r["status"] for r in lapdeform.batch(folder / "m.jsonl", client)] == \
        ["ok", "skipped", "skipped", "ok"]


def test_shards_partition_the_edits(client, folder):
    edits = [("creature.obj", f"s{k}.obj", {"handle": "group:head", "rotate": "x:5",
                                            "handle_weight": 10 ** (k % 4)}) for k in range(8)]
    write_manifest(folder / "m.jsonl", edits)
    seen = []
    for i in range(3):
        seen += [r["line"] for r in lapdeform.batch(folder / "m.jsonl", client, shard=(i, 3))]
    assert sorted(seen) == list(range(1, 9))
    with pytest.raises(ValueError, match="shard"):
        lapdeform.batch(folder / "m.jsonl", client, shard=(3, 3))


def test_the_default_client_is_a_local_cluster(folder, driver):
    options = {"handle": "group:right_end", "rotate": "x:5"}
    write_manifest(folder / "m.jsonl", [("bar.obj", "x.obj", options)])
    assert [r["status"] for r in lapdeform.batch(str(folder / "m.jsonl"))] == ["ok"]
    # What the default cluster wrote is the driver's edit, byte for byte.
    subprocess.run([str(driver), "deform", str(folder / "bar.obj"), "-o", str(folder / "driver.obj"),
                    "--quiet"] + flags(options), check=True)
    assert (folder / "x.obj").read_bytes() == (folder / "driver.obj").read_bytes()


def test_an_unreadable_manifest_raises_oserror(folder):
    with pytest.raises(OSError, match="cannot read the manifest"):
        lapdeform.batch(folder / "absent.jsonl")
