import os
import sys


def _main() -> int:
    try:
        from hrspec.cli import main
    except KeyboardInterrupt:  # before the command's own handling starts
        sys.stderr.write("hrspec: interrupted\n")
        return 130
    return main()


status = _main()
if status in (130, 143):
    # A KeyboardInterrupt raised inside code that a C extension ran through PyRun_String
    # (dd.cudd does) sets CPython's "unhandled interrupt" flag even though hrspec handled it,
    # and ``python -m`` would then end the process by SIGINT instead of with this status.
    # Output files are already settled (``finally`` clauses ran), so leave at once.
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(status)
sys.exit(status)
