"""Exceptions of the bag tools."""

from __future__ import annotations


class BagError(Exception):
    """A bag cannot be read, written or used (missing, malformed, wrong topic type, exists)."""
