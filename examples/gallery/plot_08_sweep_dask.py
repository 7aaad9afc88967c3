"""
A sweep on a local Dask cluster
===============================

A base case and axes over any case key; every case runs on the cluster's workers: here a local cluster of two
workers in this process (a cluster of processes needs a script with an ``if __name__ == "__main__":`` guard, or
the command line: ``quartercar sweep SWEEP.toml --executor dask --workers 2``, ``--scheduler tcp://host:8786`` for
a real cluster).
"""

import tempfile

import matplotlib.pyplot as plt
from dask.distributed import Client, LocalCluster

from quartercar.plotting import sweep_plot
from quartercar.studies import load_sweep, run_sweep

sweep = load_sweep(
    {
        "base": {"model": {"name": "hfm-rb"}, "controller": {"kind": "lqr"}, "actuator": {"kind": "first-order"}},
        "axes": {
            "loop.control_rate_hz": [200, 500, 1000, 2000],
            "model.parameters.bushing_stiffness": {"from": 2e5, "to": 2e6, "num": 4, "scale": "log"},
        },
        "method": "auto",  # exact: every case is a linear digital loop
    }
)
cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
with cluster, Client(cluster) as client, tempfile.TemporaryDirectory() as out:
    table = run_sweep(sweep, out, client.get_executor())
print(table[["axis loop.control_rate_hz", "axis model.parameters.bushing_stiffness", "body_acc 50-500"]])
sweep_plot(table, "body_acc 50-500", "loop.control_rate_hz", "model.parameters.bushing_stiffness")
plt.show()
