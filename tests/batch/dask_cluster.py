"""A dask.distributed LocalCluster on loopback with 2 worker processes, in its own process.

Prints the scheduler address on one line, then serves until its stdin closes.
(The scheduler lives apart from the process under test, as on a real cluster.)
"""
import logging
import sys

if __name__ == "__main__":
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=logging.CRITICAL) as cluster:
        print(cluster.scheduler_address, flush=True)
        sys.stdin.read()
