"""Benchmark: Dask's per-task overhead on a local cluster of 2 worker processes (no-op tasks), the
figure docs/sweeps.md uses to cost a sweep on a cluster. The last line is one JSON object.
``--smoke``: 10 and 20 tasks (benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_dask_overhead.py [--tasks N [N ...]] [--smoke]
"""

import json
import logging
import time

import smoke


def noop(x):
    return x


def main() -> None:
    parser = smoke.parser(__doc__)
    parser.add_argument("--tasks", type=int, nargs="+", default=[500, 2000], help="the batch sizes timed")
    args = smoke.parse_args(parser, {"tasks": [10, 20]})
    from dask.distributed import Client, LocalCluster
    out = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.gather(client.map(noop, range(50), pure=False))             # warm-up
        for n in args.tasks:
            t = time.perf_counter()
            client.gather(client.map(noop, range(n), pure=False))
            dt = time.perf_counter() - t
            out[n] = dt / n * 1e3
            print(f"{n} no-op tasks on 2 worker processes: {dt:.2f} s, {out[n]:.2f} ms per task")
    print(json.dumps({"ms_per_task": {str(k): round(v, 3) for k, v in out.items()}}))


if __name__ == "__main__":
    main()
