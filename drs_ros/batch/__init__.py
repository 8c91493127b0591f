"""Batch work on Dask: many independent items (bags to replay, pairs to fit), a local cluster by default or an
existing one, progress with ETA, resumable (finished items are kept and skipped on a rerun), and results that do
not depend on how many workers ran them.

Public API: :func:`run_items`, :func:`claim_folder`, :func:`item_key`, :class:`Item`, :class:`BatchError`,
:func:`dask_client`, :data:`KEPT_ATTRIBUTE` (what an interrupted batch kept, on its KeyboardInterrupt).
"""

from drs_ros.batch.engine import (
    KEPT_ATTRIBUTE,
    BatchError,
    BatchReport,
    Item,
    claim_folder,
    dask_client,
    item_key,
    run_items,
)

__all__ = [
    "KEPT_ATTRIBUTE", "BatchError", "BatchReport", "Item", "claim_folder", "dask_client", "item_key", "run_items",
]
