"""What a Python test does when a corpus file or a tool it needs is missing (the
rule ASEKIT_SKIP_UNLESS_CI of tests/test_paths.h keeps for the C++ tests): under
CI=true it fails; elsewhere the script is skipped (exit 77, which CTest reports
as skipped, with SKIP_RETURN_CODE 77) or the part that needs it is left out.
Scripts import it with
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
"""
import os
import shutil
import sys

CI = os.environ.get("CI") == "true"


def missing(paths=(), tools=()):
    """The paths that do not exist and the tools that are not on PATH."""
    return [p for p in paths if not os.path.exists(p)] + [t for t in tools if shutil.which(t) is None]


def require(paths=(), tools=(), hint=""):
    """Ends the script when something is missing: exit 1 (FAIL) under CI=true, else 77 (SKIP)."""
    gone = missing(paths, tools)
    if gone:
        print(("FAIL" if CI else "SKIP") + ": missing " + ", ".join(gone) + (" (%s)" % hint if hint else ""))
        sys.exit(1 if CI else 77)


def have(check, paths=(), tools=(), hint=""):
    """True when nothing is missing. Else False, and the part that needs them is
    left out: under CI=true check(False, why) records the failure, elsewhere a
    SKIP line says what was left out. `check(cond, why)` is the script's own."""
    gone = missing(paths, tools)
    if gone:
        why = "missing " + ", ".join(gone) + (" (%s)" % hint if hint else "")
        if CI:
            check(False, why)
        else:
            print("SKIP " + why)
    return not gone
