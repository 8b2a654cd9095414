"""The studies: batches of deorbits above the propagators (scans, Monte Carlo, the compliance
study), one batch engine under them, and the studies built on the averaged model (the drag fit
from element sets, the averaged-vs-DROMO comparison). Each kind of batch is one
:class:`~baretether.studies.study.Study` in :mod:`baretether.studies.registry`."""
