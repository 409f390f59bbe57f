"""FMU instances opened in threads at once (the identification runs its sweeps side by side) keep the process's
working folder: fmpy's loader changes folder and back, so two loads at once could leave the process in another
instance's unzip folder, deleted when that instance closes (then every os.getcwd() fails: seen in CI)."""
import os
from concurrent.futures import ThreadPoolExecutor

from classifier.fmu import ClampPipe


def _open_run_close(i):
    with ClampPipe(2 if i % 2 else 3) as fmu:
        run = fmu.run({"excitation": 3}, stop_time=0.002, output_interval=1e-3)
    return run.ok


def test_threads_loading_fmus_leave_the_working_folder_alone():
    before = os.getcwd()
    with ThreadPoolExecutor(8) as pool:
        assert all(pool.map(_open_run_close, range(160)))
    assert os.getcwd() == before            # and it still exists (getcwd would raise otherwise)
