import os
import sys

from hrspec._console import main

status = main()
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
