"""Thread safety and the released GIL."""
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import machdiag
from conftest import impacts

FS = 12_000.0
RPM = 1797.0


def records():
    f = machdiag.fault_frequencies("skf-6205", RPM / 60)
    out = []
    for i in range(8):
        hz = (f["bpfi"], f["bpfo"], f["ball_fault"], 0)[i % 4]
        out.append(impacts(hz, fs=FS, seconds=2.0, noise=0.5, seed=i))
    return out


def run(x):
    return machdiag.diagnose(x, FS, rpm=RPM, bearing="skf-6205").to_json()


def test_threads_give_the_sequential_results():
    xs = records()
    sequential = [run(x) for x in xs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for _ in range(2):
            assert list(pool.map(run, xs)) == sequential


def test_one_array_shared_by_threads():
    x = records()[0]
    want = machdiag.feature_plot(np.abs(x), FS, feature="all", n_max=2000)
    with ThreadPoolExecutor(max_workers=4) as pool:
        got = list(pool.map(lambda _: machdiag.feature_plot(np.abs(x), FS, feature="all", n_max=2000), range(8)))
    for g in got:
        for k in want:
            np.testing.assert_array_equal(g[k], want[k])


def test_the_gil_is_released_while_computing():
    # While a long diagnosis runs in another thread, this thread keeps running Python code:
    # with the GIL held it could not (it would wait for the whole call).
    x = impacts(0, fs=48_000.0, seconds=10.0, seed=2)
    done = threading.Event()
    result = {}

    def work():
        result["d"] = machdiag.diagnose(x, 48_000.0, rpm=RPM, bearing="skf-6205")
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
    t.join()
    assert result["d"].verdict == "healthy"
    assert ticks > 10_000, ticks
