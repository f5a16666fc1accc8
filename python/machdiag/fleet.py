"""Diagnose a fleet of recordings: a folder of files, one verdict each, on Dask.

>>> from machdiag.fleet import diagnose_folder            # doctest: +SKIP
>>> rows = diagnose_folder("recordings/", fs=12_000, rpm=1797, bearing="skf-6205")

Each recording is a file: ``.npy`` (one-dimensional array), or what ``machdiag
diagnose`` reads (`machdiag.read_recording`): ``.csv`` (the last column, any dialect),
``.wav`` (the first channel, its own rate), ``.mat`` (the only or the ``*_DE_time``
variable), ``.f32`` / ``.f64`` (raw little-endian samples). A ``manifest.csv`` in the folder
(columns ``name`` and any of ``sampling_hz``, ``rpm``, ``bearing``; the CWRU folder's
manifest is one) gives each file its own sampling rate, speed and bearing; the keyword
arguments are the defaults for what it does not say, and without either a file's own
stored rate (WAV) and speed (a CWRU .mat file's ``X105RPM``) are used.

With ``client=None`` the work runs on Dask's default scheduler (threads: machdiag releases
the GIL); pass a ``dask.distributed.Client`` to run it on a cluster (a ``LocalCluster`` here,
the same code on a real one). Each row: ``name``, ``verdict``, ``margin``, the three fault
margins, ``fs``, ``rpm``, ``bearing``, ``seconds`` and ``error`` (the message when a file
could not be diagnosed; the other files go on).
"""
import csv
import os
import pathlib
import time

import numpy as np

from . import _core

SUFFIXES = (".npy", ".f32", ".f64", ".csv", ".wav", ".mat")


def read_recording(path):
    """The samples of one recording and the rate and shaft speed (rpm) it stores, if any:
    ``.npy`` by NumPy, the other formats as the command line reads them
    (`machdiag.read_recording`)."""
    path = pathlib.Path(path)
    if path.suffix.lower() == ".npy":
        return np.load(path), None, None
    return _core.read_recording(path, return_rpm=True)


def read_manifest(folder):
    """`manifest.csv`'s rows by name (stripped of the file suffix), or {}."""
    p = pathlib.Path(folder) / "manifest.csv"
    if not p.is_file():
        return {}
    with open(p, newline="") as f:
        return {row["name"].strip(): row for row in csv.DictReader(f)}


def jobs(folder, fs=None, rpm=None, bearing=None):
    """One job (dict: path, name, fs, rpm, bearing) per recording in `folder`, sorted by name."""
    folder = pathlib.Path(folder)
    manifest = read_manifest(folder)
    out = []
    for path in sorted(folder.iterdir()):
        if path.suffix.lower() not in SUFFIXES or path.name == "manifest.csv":
            continue
        row = manifest.get(path.stem, {})
        pick = lambda key, default, cast: cast(row[key]) if row.get(key) else default
        out.append({
            "path": str(path),
            "name": path.stem,
            "fs": pick("sampling_hz", fs, float),
            "rpm": pick("rpm", rpm, float),
            "bearing": pick("bearing", bearing, str),
        })
    return out


def diagnose_job(job):
    """Diagnoses one job; never raises (the row's `error` says what went wrong)."""
    row = {"name": job["name"], "verdict": None, "margin": None, "inner_race": None,
           "outer_race": None, "ball": None, "fs": job["fs"], "rpm": job["rpm"],
           "bearing": job["bearing"], "seconds": None, "error": None}
    start = time.perf_counter()
    try:
        x, stored_fs, stored_rpm = read_recording(job["path"])
        fs = job["fs"] or stored_fs
        rpm = job["rpm"] or stored_rpm
        if fs is None:
            raise ValueError(f"{job['name']}: no sampling rate (give fs= or a manifest)")
        if rpm is None:
            raise ValueError(f"{job['name']}: no speed (give rpm= or a manifest)")
        d = _core.diagnose(x, fs, rpm=rpm, bearing=job["bearing"],
                           source=os.path.basename(job["path"]))
        row.update(verdict=d.verdict, margin=d.margin, fs=fs, rpm=rpm, **d.indicators)
    except (ValueError, TypeError, OSError) as e:
        row["error"] = str(e)
    row["seconds"] = time.perf_counter() - start
    return row


def diagnose_folder(folder, fs=None, rpm=None, bearing=None, client=None, npartitions=None):
    """Diagnoses every recording in `folder` on Dask (see the module documentation); returns
    the rows in file-name order."""
    import dask.bag as db

    work = jobs(folder, fs=fs, rpm=rpm, bearing=bearing)
    if not work:
        return []
    bag = db.from_sequence(work, npartitions=npartitions or min(len(work), 64))
    rows = bag.map(diagnose_job)
    if client is not None:
        return client.compute(rows).result()
    return rows.compute()
