"""Command-line entry points (``drs_assess``, ``drs_simulate``, ...)."""
