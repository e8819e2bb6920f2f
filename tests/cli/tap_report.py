"""The TAP reporting the Python CLI tests share: report(ok, desc, detail) and finish()."""
import sys

_count = _failed = 0


def report(ok, desc, detail=""):
    """One TAP line; the detail is printed as a comment only when the check fails."""
    global _count, _failed
    _count += 1
    if not ok:
        _failed += 1
    print(f"{'ok' if ok else 'not ok'} {_count} - {desc}")
    if detail and not ok:
        # Every line of the detail as a TAP comment: a bare line breaks the TAP parse.
        for line in str(detail).splitlines():
            print(f"# {line}")


def finish():
    """The plan line, and the exit status (1 when any check failed)."""
    print(f"1..{_count}")
    sys.exit(1 if _failed else 0)
