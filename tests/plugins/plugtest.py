"""What the tests/plugins scripts share: failures, checks, and running a case in a fresh
temporary folder that is removed when the case passes and kept (its path printed) when it
fails."""
import shutil
import sys
import tempfile


class Fail(Exception):
    pass


def ensure(cond, what):
    if not cond:
        raise Fail(what)


def run_in_tmp(fn, prefix):
    """Run fn(tmp); return the process exit code (0 passed, 1 failed)."""
    tmp = tempfile.mkdtemp(prefix=prefix)
    try:
        fn(tmp)
    except Fail as e:
        print(f"FAIL: {e}\n(kept {tmp})", file=sys.stderr)
        return 1
    shutil.rmtree(tmp)
    return 0
