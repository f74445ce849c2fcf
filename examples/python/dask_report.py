"""The failure-tolerance report of an arm computed in parts on a Dask cluster, then merged.

Each part (`Arm.report_part(i, n, ...)`: the joints j with (j - 1) mod n = i - 1, the healthy arm
in part 1) is one task; a worker loads the arm itself from its source (a path every worker can
read, or an embedded arm's name), computes its part and hands back plain data; the client merges
the parts (`freeswing.merge`) into exactly the report one process computes.

    python examples/python/dask_report.py paper-spatial --parts 4 --resolution 0.3
    python examples/python/dask_report.py fixtures/urdf/franka_panda/panda.urdf --tip panda_hand_tcp

Without --scheduler it starts a LocalCluster of two worker processes; with --scheduler
tcp://host:8786 it uses a running cluster (dask-scheduler and dask-worker on the machines).
"""

import argparse
import json

import freeswing


def part(source, tip, index, count, options):
    """One part of the report, computed where the task runs."""
    arm = freeswing.load(source, tip=tip)
    return arm.report_part(index, count, **options)


def report_on(client, source, tip=None, parts=4, **options):
    """The report of the arm at `source`, its parts run as tasks of `client`."""
    futures = [
        client.submit(part, source, tip, i, parts, options, pure=False)
        for i in range(1, parts + 1)
    ]
    return freeswing.merge(client.gather(futures))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("arm")
    p.add_argument("--tip")
    p.add_argument("--parts", type=int, default=4)
    p.add_argument("--resolution", type=float)
    p.add_argument("--scheduler", help="address of a running Dask scheduler")
    p.add_argument("--json", help="write the report here")
    a = p.parse_args()
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
    with client:
        report = report_on(client, a.arm, a.tip, a.parts, resolution=a.resolution)
    for j in report["joints"]:
        print(f"joint {j['joint']}: {100 * j['retained']:5.1f} % of the healthy workspace stably reachable")
    print(f"worst: joint {report['worst_joint']}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
