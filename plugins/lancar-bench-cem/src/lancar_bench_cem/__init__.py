"""A cross-entropy-method backbone for lancar-bench, registered as ``cem``."""
