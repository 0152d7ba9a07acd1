"""Scenarios and large grids on a ``dask.distributed`` cluster.

:func:`run` splits a scenario into the chunks of ``rubfric run`` (one velocity sweep at one
temperature, pressure and parameter value), maps them on the cluster and assembles the
results table; :func:`friction` does the same for a large broadcast grid. The result is
identical, row for row and bit for bit, to :func:`rubfric.run` / :func:`rubfric.friction`:
every chunk is computed by the same engine code wherever it runs, and the table is laid
out by the engine on the client. A scenario's sensitivity bands (``[uncertainty.MODEL]``)
travel with their chunks: the band at a point needs only the perturbed models at that
point, which every worker prepares with the plan.

The scenario's inputs (its text, and the bytes of the compound, surface and table files it
read on the client) are scattered to every worker once; each worker process prepares the
models once and keeps them for the tasks that follow, so workers need no shared file
system. Tasks are pure functions of their inputs: a lost worker's tasks are recomputed by
Dask elsewhere, with the same numbers. Each submission has keys of its own.

Any ``distributed.Client`` works: a ``LocalCluster`` on one machine,
``Client("tcp://scheduler:8786")``, ``dask_jobqueue`` (SLURM, PBS, ...) on HPC,
``dask_kubernetes`` on Kubernetes. Progress shows on the Dask dashboard, or with
``progress=True`` in Dask's own progress bar.
"""

from __future__ import annotations

import hashlib
import math
import pickle
import uuid
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _native
from . import Compound, Surface, _check_model_objects, _flat, _points, _scenario_source, _table

__all__ = ["run", "submit", "Run", "friction"]

# Per worker process: prepared scenarios and models by the hash of their inputs, so that a
# worker prepares each once, however many of its tasks it runs.
_PREPARED: Dict[str, Any] = {}
_KEEP = 8
# Client side: prepares the plan that lays out a table while the cluster computes.
_LAYOUT_POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rubfric-layout")


def _cached(token: str, make):
    prepared = _PREPARED.get(token)
    if prepared is None:
        if len(_PREPARED) >= _KEEP:
            _PREPARED.clear()
        prepared = _PREPARED[token] = make()
    return prepared


class _Inputs:
    """What a worker needs to prepare a scenario: its text, base and files' bytes."""

    def __init__(self, token: str, state: Tuple[Any, ...]):
        self.token = token
        self.state = state


def _scenario_chunks(inputs: _Inputs, indices: List[int], threads: Optional[int]):
    text, base, files = inputs.state
    prepared = _cached(inputs.token, lambda: _native.ScenarioPlan.load(text, base, files, threads))
    return prepared.evaluate(indices, threads)


def _token(obj: Any) -> str:
    return hashlib.sha256(pickle.dumps(obj, protocol=4)).hexdigest()


def _default_tasks(client, items: int) -> int:
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    # a few tasks per worker thread: balance and recovery without per-task overhead
    threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()) or workers
    return max(1, min(items, 4 * threads))


def _batches(n: int, tasks: int) -> List[List[int]]:
    size = math.ceil(n / tasks)
    return [list(range(i, min(n, i + size))) for i in range(0, n, size)]


def _wait(client, futures, progress: bool):
    if progress:
        from distributed import progress as dask_progress

        dask_progress(futures)
    return client.gather(futures)


class Run:
    """A scenario submitted to a cluster (:func:`submit`): its Dask futures, one per task.
    :meth:`result` waits and assembles the table (on the client, by the engine)."""

    def __init__(self, client, futures, inputs, layout, progress: bool):
        self.client = client
        self.futures = futures
        # the scattered inputs stay referenced until the table is assembled: a task lost
        # with a worker is recomputed from them
        self._inputs = inputs
        self._layout = layout
        self._progress = progress

    @property
    def point_count(self) -> int:
        """Rows of the results table."""
        return self._layout.result().point_count

    def result(self, as_arrays: bool = False):
        """The results table (waits for the tasks; lost ones are recomputed by Dask)."""
        results = _wait(self.client, self.futures, self._progress)
        chunks = [(np.require(values, dtype=np.float64, requirements=["C", "A"]), status, band_status)
                  for batch in results for values, status, band_status in batch]
        return _table(*self._layout.result().table(chunks), as_arrays)


def submit(scenario: Any, client, *, tasks: Optional[int] = None, threads: Optional[int] = None,
           progress: bool = False) -> Run:
    """Submits a scenario (file or dict) to ``client``'s cluster without waiting; see
    :func:`run`."""
    text, base = _scenario_source(scenario)
    # read the inputs once here (a bad scenario fails before any task); their bytes go to
    # every worker, which prepares the models
    state = tuple(_native.ScenarioPlan.read_inputs(text, base))
    inputs = _Inputs(_token(state), state)
    # the client prepares the plan too, to lay out the table, while the workers compute
    # (the engine releases the GIL)
    layout = _LAYOUT_POOL.submit(_native.ScenarioPlan.load, *state, threads)
    n = _native.ScenarioPlan.chunk_count_of(text, base)
    # keys of this submission only: a run submitted again while the cluster forgets the
    # last one's keys would otherwise wait on data being released
    run_id = uuid.uuid4().hex[:12]
    [remote] = client.scatter([inputs], broadcast=True, hash=False)
    batches = _batches(n, tasks or _default_tasks(client, n))
    futures = client.map(
        _scenario_chunks,
        [remote] * len(batches),
        batches,
        [threads] * len(batches),
        key=[f"rubfric-run-{inputs.token[:12]}-{run_id}-{i}" for i in range(len(batches))],
    )
    return Run(client, futures, remote, layout, progress)


def run(scenario: Any, client, *, tasks: Optional[int] = None, threads: Optional[int] = None,
        as_arrays: bool = False, progress: bool = False):
    """Runs a scenario (file or dict) on ``client``'s cluster; returns the table of
    :func:`rubfric.run` (the columns of ``results.csv``), identical to it.

    ``tasks``: number of Dask tasks (default four per worker thread), each a run of
    consecutive chunks; ``threads``: engine threads per task (default: every core of the
    worker).
    """
    return submit(scenario, client, tasks=tasks, threads=threads, progress=progress).result(as_arrays)


class _Model:
    """What a worker needs to evaluate one model at points: compound, surface, options."""

    def __init__(self, token: str, model: str, compound: Compound, surface: Surface,
                 options: Dict[str, Any]):
        self.token = token
        self.model = model
        self.compound = compound
        self.surface = surface
        self.options = options


def _friction_block(spec: _Model, v, t, p, s, strict: bool, threads: Optional[int]):
    prepared = _cached(spec.token, lambda: _native.Model(spec.model, spec.compound._native,
                                                         spec.surface._native, spec.options, threads))
    return prepared.evaluate(_flat(v), _flat(t), _flat(p), None if s is None else _flat(s), strict, threads)


def friction(model: str, compound: Compound, surface: Surface, velocity: Any, temperature: Any,
             pressure: Any, *, client, standstill_time: Any = None, points_per_task: int = 2048,
             as_arrays: bool = False, strict: bool = False, threads: Optional[int] = None,
             progress: bool = False, **options: Any):
    """:func:`rubfric.friction` on ``client``'s cluster: the broadcast grid is cut into
    blocks of ``points_per_task`` points (whole velocity sweeps stay together when the
    velocity varies fastest); the table is identical to the local one."""
    _check_model_objects(compound, surface)
    v, t, p, s, _shape = _points(velocity, temperature, pressure, standstill_time)
    spec = _Model(_token((model, compound.__reduce__()[1], surface.__reduce__()[1], sorted(options.items()))),
                  model, compound, surface, dict(options))
    run_id = uuid.uuid4().hex[:12]
    [remote] = client.scatter([spec], broadcast=True, hash=False)
    n = v.size
    size = max(2, int(points_per_task))
    size += size % 2  # even: models that pair velocities pair them as in one sweep
    starts = list(range(0, n, size))
    futures = [
        client.submit(
            _friction_block, remote, v[i:i + size], t[i:i + size], p[i:i + size],
            None if s is None else s[i:i + size], strict, threads,
            key=f"rubfric-friction-{spec.token[:12]}-{run_id}-{i}",
        )
        for i in starts
    ]
    blocks = _wait(client, futures, progress)
    columns = blocks[0][0]
    data = []
    for k, name in enumerate(columns):
        parts = [b[1][k] for b in blocks]
        if isinstance(parts[0], list):
            data.append([x for part in parts for x in part])
        else:
            data.append(np.concatenate(parts))
    return _table(columns, data, as_arrays)
