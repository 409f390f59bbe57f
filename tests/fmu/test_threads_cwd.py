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
        assert all(pool.map(_open_run_close, range(64)))
    assert os.getcwd() == before            # and it still exists (getcwd would raise otherwise)


def test_loads_do_not_overlap_and_the_folder_is_restored(tmp_path):
    """The contract itself, deterministic: a loader that changes folder and does not come back (as fmpy's when
    a library fails to load), called from four threads at once."""
    import threading
    import time

    from classifier.fmu import session

    active, peak, guard = [0], [0], threading.Lock()

    class Loader:
        def __init__(self, folder):
            with guard:
                active[0] += 1
                peak[0] = max(peak[0], active[0])
            os.chdir(folder)
            time.sleep(0.05)
            with guard:
                active[0] -= 1

    folders = []
    for i in range(4):
        (tmp_path / str(i)).mkdir()
        folders.append(str(tmp_path / str(i)))
    before = os.getcwd()
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda f: session._load(Loader, folder=f), folders))
    assert peak[0] == 1 and os.getcwd() == before
