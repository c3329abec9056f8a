# A run stopped early (a step budget, or Ctrl-C while the library holds no GIL) leaves a folder
# that resume_triaxial finishes.
import os
import signal
import threading
import time

import numpy as np
import pytest

import flexmem
from conftest import tiny_case


def finished_like_an_uninterrupted_run(run):
    shear = run.shear
    assert shear["axial_strain"][-1] == pytest.approx(0.01, abs=2e-3)
    assert np.all(np.diff(run.history["step"]) >= 0)  # in order (a stage's last row and the next one's first share a step)


def test_stopped_run_resumes_to_the_end(tmp_path):
    stopped = flexmem.run_triaxial(tiny_case("rigid"), tmp_path, stop_after_steps=2000)
    assert not stopped.finished and stopped.steps == 2000
    assert (tmp_path / "checkpoint.h5").exists()
    assert flexmem.read_run(tmp_path).history["step"][-1] <= 2000
    done = flexmem.resume_triaxial(tmp_path)
    assert done.finished and done.steps > 2000
    finished_like_an_uninterrupted_run(flexmem.read_run(tmp_path))


def test_ctrl_c_checkpoints_and_raises_keyboard_interrupt(tmp_path):
    sent = threading.Event()

    def press_ctrl_c():
        # Runs only if run_triaxial released the GIL; the run writes its opening checkpoint first.
        deadline = time.monotonic() + 60
        while not (tmp_path / "checkpoint.h5").exists() and time.monotonic() < deadline:
            time.sleep(0.005)
        os.kill(os.getpid(), signal.SIGINT)
        sent.set()

    presser = threading.Thread(target=press_ctrl_c)
    presser.start()
    with pytest.raises(KeyboardInterrupt, match="resume_triaxial"):
        flexmem.run_triaxial(tiny_case("rigid"), tmp_path)
    presser.join()
    assert sent.is_set()
    # Python's own SIGINT handler is back.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert "signal 2 received" in flexmem.read_run(tmp_path).notes
    done = flexmem.resume_triaxial(tmp_path)
    assert done.finished
    finished_like_an_uninterrupted_run(flexmem.read_run(tmp_path))
