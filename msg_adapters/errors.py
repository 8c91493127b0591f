"""Exceptions of the message adapters."""

from __future__ import annotations


class AdapterError(Exception):
    """A message cannot be converted (unsupported layout, missing or mistyped field)."""
