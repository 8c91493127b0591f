"""Exceptions of the data subsystem."""

from __future__ import annotations


class DataError(Exception):
    """An input file is missing or malformed; the message names the file, row and column."""
