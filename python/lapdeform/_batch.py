"""Batches of edits on a dask.distributed cluster: `lapdeform.batch`.

The manifest is the driver's (`lapdeform batch`, docs/batch.md): JSON Lines, one edit a line,
``{"input": PATH, "output": PATH, "options": {"handle": "group:head", "rotate": "x:15", ...}}``.
The C++ runner reads it and groups the edits that share one factorisation (one mesh, one
constraint set, one set of options); each group is one task, run on a worker by the same C++
code as the driver's, so the outputs are the driver's bytes.
"""

import json
import os

from . import _lapdeform


def _run_group(folder, edits):
    """One task: a group of (index, line, text) edits, run on the worker's copy of the module."""
    return [(index, json.loads(text)) for index, text in _lapdeform._batch_run_group(folder, edits)]


def batch(manifest, client=None, *, shard=None):
    """Runs a manifest of edits on a dask.distributed client; one dict per edit, in manifest order.

    manifest: the path of a JSON Lines manifest; relative paths in it resolve against its folder,
    which every worker must see at the same path (a shared file system).
    client: a ``distributed.Client`` (of a LocalCluster, or ``Client("tcp://scheduler:8786")``);
    None starts a LocalCluster of one single-thread worker per core, in this process, for the
    call.
    shard: (I, N) runs only the groups k with k mod N = I, as ``lapdeform batch --shard I/N``.

    Each result has ``line``, ``input``, ``output``, ``status`` ("ok", "error" or "skipped": every
    output existed and was newer than the input), ``error`` (for an error), ``frames`` (for
    frames > 1), ``group_size`` and ``timings_ms`` (``load`` and ``setup`` of the edit's group,
    ``deform`` and ``write`` of the edit). A failing edit does not stop the others. Raises OSError
    when the manifest cannot be read, ValueError for a bad shard.
    """
    index, count = shard if shard is not None else (0, 1)
    plan = _lapdeform._batch_plan(os.fspath(manifest), index, count)
    results = {i: json.loads(text) for i, text in plan["refused"]}
    groups = plan["groups"]
    if groups:
        own = None
        if client is None:
            from distributed import Client, LocalCluster
            own = Client(LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                                      processes=False, dashboard_address=None))
            client = own
        try:
            futures = client.map(_run_group, [plan["folder"]] * len(groups), groups, pure=False)
            for done in client.gather(futures):
                results.update(done)
        finally:
            if own is not None:
                cluster = own.cluster
                own.close()
                cluster.close()
    return [results[i] for i in sorted(results)]
