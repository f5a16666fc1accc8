"""Diagnose a folder of recordings on Dask and print the verdicts as a table.

  python python/examples/fleet_dask.py FOLDER [--fs HZ] [--rpm RPM] [--bearing NAME]
                                              [--workers N] [--scheduler ADDRESS] [--csv OUT]

Without --scheduler a LocalCluster of --workers processes (default 2) is started here;
with --scheduler tcp://host:8786 the same code runs on that cluster (each worker needs
`pip install ./python`). Per-file rate, speed and bearing come from FOLDER/manifest.csv
when it has them (the CWRU folder's does): e.g.

  python python/examples/fleet_dask.py ../shared/data/cwru --bearing skf-6205
"""
import argparse
import csv
import sys
import time

from dask.distributed import Client, LocalCluster

from machdiag.fleet import diagnose_folder

COLUMNS = ["name", "verdict", "margin", "inner_race", "outer_race", "ball", "fs", "rpm",
           "bearing", "seconds", "error"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folder")
    p.add_argument("--fs", type=float)
    p.add_argument("--rpm", type=float)
    p.add_argument("--bearing")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scheduler")
    p.add_argument("--csv")
    a = p.parse_args(argv)
    start = time.perf_counter()
    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        rows = diagnose_folder(a.folder, fs=a.fs, rpm=a.rpm, bearing=a.bearing, client=client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    fmt = lambda v: "" if v is None else (f"{v:.2f}" if isinstance(v, float) else str(v))
    table = [[fmt(r[c]) for c in COLUMNS] for r in rows]
    widths = [max(len(c), *(len(t[i]) for t in table)) if table else len(c) for i, c in enumerate(COLUMNS)]
    print("  ".join(c.rjust(w) for c, w in zip(COLUMNS, widths)))
    for t in table:
        print("  ".join(v.rjust(w) for v, w in zip(t, widths)))
    counts = {}
    for r in rows:
        counts[r["verdict"] or "error"] = counts.get(r["verdict"] or "error", 0) + 1
    print(f"{len(rows)} recordings in {time.perf_counter() - start:.1f} s: "
          + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            w.writerows(rows)
    return 1 if any(r["error"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
