"""What the end-to-end test scripts share: `expect` records a failed check
and goes on, `main` runs the named test (or all of them), each in a fresh
temporary folder, and exits non-zero if any check failed."""
import sys
import tempfile

FAILURES = []


def expect(cond, msg):
    if not cond:
        FAILURES.append(msg)
        print("FAIL:", msg)


def main(tests, only=None):
    ran = 0
    for t in tests:
        if only and t.__name__ != only:
            continue
        before = len(FAILURES)
        with tempfile.TemporaryDirectory() as tmp:
            t(tmp)
        ran += 1
        print(("ok  " if len(FAILURES) == before else "FAIL") + " " + t.__name__)
    if ran == 0:
        print("no test named", only)
        sys.exit(1)
    sys.exit(1 if FAILURES else 0)
