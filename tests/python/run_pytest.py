"""ctest's entry to the pytest suite: exit 77 (ctest: skipped) when pytest is not installed."""
import sys

try:
    import pytest
except ImportError:
    print("python_api: skipped: pytest is not installed (Debian: python3-pytest)")
    sys.exit(77)

sys.exit(pytest.main(sys.argv[1:]))
