"""hrspec.formats: file formats read and written by hrspec. JSON games of ``hrspec game``
(:mod:`.jsongame`), PGSolver parity games (:mod:`.pgsolver`, with the fast reader
:mod:`.pgsolver_fast`) and automaton files in JSON and HOA (:mod:`.automaton`)."""
