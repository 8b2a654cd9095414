"""The deorbiting module: a mission's context (environment and tether built once), the force
kernel, the DROMO and averaged propagators, the summary of a run, batches of cases, the
compliance study and the drag fit. :mod:`baretether.mission.deorbit` is the entry point."""
