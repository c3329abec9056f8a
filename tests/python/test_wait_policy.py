# `import flexmem` gives libgomp the passive wait policy of the flexmem command (a waiting thread
# sleeps at once instead of spinning), unless the user chose one. Read back from libgomp itself:
# OMP_DISPLAY_ENV=verbose makes it print the settings it initialised with when it is loaded, and
# passive means a spin count of 0 (libgomp's own default is 300000 spins).
import os
import subprocess
import sys


def libgomp_settings(**env):
    clean = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "OMP_DISPLAY_ENV")}
    clean.update(env, OMP_DISPLAY_ENV="verbose")
    code = "import os, flexmem; print('policy in environ:', os.environ.get('OMP_WAIT_POLICY'))"
    done = subprocess.run([sys.executable, "-c", code], env=clean, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "OPENMP DISPLAY ENVIRONMENT BEGIN" in done.stderr, "libgomp did not initialise with the module"
    return done.stdout, done.stderr


def test_import_sets_the_passive_wait_policy_before_libgomp_starts():
    stdout, stderr = libgomp_settings()
    assert "policy in environ: passive" in stdout
    assert "OMP_WAIT_POLICY = 'PASSIVE'" in stderr
    assert "GOMP_SPINCOUNT = '0'" in stderr


def test_a_policy_the_user_set_is_kept():
    stdout, stderr = libgomp_settings(OMP_WAIT_POLICY="active")
    assert "policy in environ: active" in stdout
    assert "OMP_WAIT_POLICY = 'ACTIVE'" in stderr


def test_a_spin_count_the_user_set_is_kept():
    stdout, stderr = libgomp_settings(GOMP_SPINCOUNT="1000")
    assert "policy in environ: None" in stdout
    assert "GOMP_SPINCOUNT = '1000'" in stderr
