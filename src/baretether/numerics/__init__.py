"""Step formulas, the step-size controller, the error norm and the bracketing root finder the
propagators share: small numba helpers over arrays (the right-hand sides stay with their
propagators: numba's cache misses on function arguments, docs/architecture.md)."""
