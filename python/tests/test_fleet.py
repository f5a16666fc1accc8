"""The fleet example: a folder of recordings on a two-worker Dask LocalCluster."""
import csv
import importlib.util

import numpy as np
import pytest

import machdiag
from conftest import REPO, impacts

FS = 12_000.0
RPM = 1797.0


def make_folder(tmp_path):
    f = machdiag.fault_frequencies("skf-6205", RPM / 60)
    kinds = {"inner": (f["bpfi"], RPM / 60), "outer": (f["bpfo"], None), "healthy": (0, None)}
    want = {}
    rows = []
    for i, (kind, (hz, mod)) in enumerate(kinds.items()):
        x = impacts(hz, fs=FS, seconds=2.0, shaft_hz=mod, noise=0.5, seed=10 + i)
        np.save(tmp_path / f"{kind}.npy", x)
        rows.append({"name": kind, "sampling_hz": FS, "rpm": RPM})
        want[kind] = {"inner": "inner_race", "outer": "outer_race"}.get(kind, "healthy")
    # a raw float32 file with its rate from the keyword default, and a broken file
    impacts(f["bpfo"], fs=FS, seconds=2.0, noise=0.5, seed=20).astype("<f4").tofile(tmp_path / "outer2.f32")
    want["outer2"] = "outer_race"
    (tmp_path / "broken.npy").write_bytes(b"not numpy")
    with open(tmp_path / "manifest.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["name", "sampling_hz", "rpm"])
        w.writeheader()
        w.writerows(rows)
    return want


def check(rows, want):
    by = {r["name"]: r for r in rows}
    assert sorted(by) == sorted(list(want) + ["broken"])
    for name, verdict in want.items():
        assert by[name]["verdict"] == verdict, by[name]
        assert by[name]["error"] is None
    assert by["broken"]["verdict"] is None and by["broken"]["error"]


def test_fleet_on_a_two_worker_local_cluster(tmp_path):
    pytest.importorskip("dask.bag")
    distributed = pytest.importorskip("dask.distributed")
    from machdiag.fleet import diagnose_folder

    want = make_folder(tmp_path)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        rows = diagnose_folder(tmp_path, fs=FS, rpm=RPM, bearing="skf-6205", client=client)
        workers = client.scheduler_info()["workers"]
        assert len(workers) == 2
    check(rows, want)
    # the same with Dask's default (threaded) scheduler, and the same verdicts and margins
    rows2 = diagnose_folder(tmp_path, fs=FS, rpm=RPM, bearing="skf-6205")
    assert [(r["name"], r["margin"]) for r in rows2] == [(r["name"], r["margin"]) for r in rows]


def test_fleet_example_script(tmp_path, capsys):
    pytest.importorskip("dask.distributed")
    want = make_folder(tmp_path)
    spec = importlib.util.spec_from_file_location("fleet_dask", REPO / "python" / "examples" / "fleet_dask.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out_csv = tmp_path / "verdicts.csv"
    code = mod.main([str(tmp_path), "--fs", str(FS), "--rpm", str(RPM), "--bearing", "skf-6205",
                     "--workers", "2", "--csv", str(out_csv)])
    assert code == 1  # the broken file
    text = capsys.readouterr().out
    assert "5 recordings" in text and "outer_race 2" in text
    with open(out_csv) as fh:
        rows = list(csv.DictReader(fh))
    assert {r["name"]: r["verdict"] for r in rows if r["verdict"]} == want


def test_a_mat_files_own_speed_when_neither_manifest_nor_keyword_gives_one(tmp_path):
    # A CWRU-style .mat file: X200_DE_time and its speed X200RPM (1750 rpm, not the
    # module's RPM); the job has no rpm, so the file's is used and reported.
    savemat = pytest.importorskip("scipy.io").savemat
    from machdiag.fleet import diagnose_job, jobs

    rpm = 1750.0
    f = machdiag.fault_frequencies("skf-6205", rpm / 60)
    x = impacts(f["bpfo"], fs=FS, seconds=2.0, noise=0.5, seed=30)
    savemat(tmp_path / "outer.mat", {"X200_DE_time": x.reshape(-1, 1), "X200RPM": [[rpm]]})
    savemat(tmp_path / "nospeed.mat", {"X201_DE_time": x.reshape(-1, 1)})
    y, fs, stored = machdiag.read_recording(tmp_path / "outer.mat", return_rpm=True)
    assert fs is None and stored == rpm
    np.testing.assert_array_equal(y, x)
    by = {j["name"]: diagnose_job(j) for j in jobs(tmp_path, fs=FS, bearing="skf-6205")}
    assert by["outer"]["error"] is None, by["outer"]
    assert by["outer"]["rpm"] == rpm and by["outer"]["verdict"] == "outer_race"
    assert "no speed" in by["nospeed"]["error"]
