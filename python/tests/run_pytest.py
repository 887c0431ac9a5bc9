"""ctest's entry to the Python tests: runs pytest on the given test files.

Exit status 77 (registered as ctest's SKIP_RETURN_CODE) when pytest or numpy cannot be
imported by this interpreter, so a missing package is reported as skipped, never as passed;
pytest's status 5 ("no tests collected") becomes a failure, since a test file that collects
nothing tests nothing.
"""
import sys

try:
    import numpy  # noqa: F401
    import pytest
except ImportError as e:
    print(f"SKIP: {e} (install python3-pytest and python3-numpy: scripts/setup.sh)")
    sys.exit(77)

status = pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]])
if status == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("FAIL: no tests collected")
    sys.exit(1)
sys.exit(int(status))
