"""flexmem: DEM triaxial tests with a flexible membrane (bonded-ball, FEM or rigid lateral boundary).

The compiled part is flexmem._flexmem; everything it defines is available here.
"""
import os as _os

# A waiting OpenMP thread sleeps at once, as in the flexmem command (apps/wait_policy.cpp): libgomp
# spins for milliseconds by default, which on a shared machine takes the cores the working threads
# and other jobs need. libgomp reads its environment once, when it is loaded with the extension
# below, so the policy is set here first; an OMP_WAIT_POLICY or GOMP_SPINCOUNT the user set is kept.
# (A libgomp that another module loaded earlier keeps the policy it started with.)
if "OMP_WAIT_POLICY" not in _os.environ and "GOMP_SPINCOUNT" not in _os.environ:
    _os.environ["OMP_WAIT_POLICY"] = "passive"

from flexmem import _flexmem  # noqa: E402
from flexmem._flexmem import *  # noqa: E402,F401,F403
from flexmem._flexmem import __doc__, __version__  # noqa: E402,F401

for _name, _value in vars(_flexmem).items():  # flexmem.Case, flexmem.Error, ...: named where they are used
    if isinstance(_value, type) and not _name.startswith("_"):
        _value.__module__ = __name__
del _name, _value
