"""The compiled path of :func:`drs_ros.kernels.overlap.first_overlap` (imported only where numba is installed).

Pair by pair: its axes and extents, then its samples in time order until the first overlap (the arithmetic of
:func:`~drs_ros.kernels.overlap._sampled_numpy`, operation for operation).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def first_overlap_kernel(x, y, yaw, v, length, width, e, f, tau):
    """First sampled time of overlap of each pair (``e[p]``, ``f[p]``), +inf if none."""
    out = np.full(e.shape[0], np.inf)
    ax, ay, ext = np.empty(4), np.empty(4), np.empty(4)
    for p in range(e.shape[0]):
        i, j = e[p], f[p]
        cex, cey, cfx, cfy = np.cos(yaw[i]), np.sin(yaw[i]), np.cos(yaw[j]), np.sin(yaw[j])
        d0x, d0y = x[j] - x[i], y[j] - y[i]
        dvx, dvy = cfx * v[j] - cex * v[i], cfy * v[j] - cey * v[i]
        ax[0], ax[1], ax[2], ax[3] = cex, -cey, cfx, -cfy
        ay[0], ay[1], ay[2], ay[3] = cey, cex, cfy, cfx
        for a in range(4):
            ext[a] = (np.abs(ax[a] * cex + ay[a] * cey) * (0.5 * length[i])
                      + np.abs(ax[a] * -cey + ay[a] * cex) * (0.5 * width[i])
                      + (np.abs(ax[a] * cfx + ay[a] * cfy) * (0.5 * length[j])
                         + np.abs(ax[a] * -cfy + ay[a] * cfx) * (0.5 * width[j])))
        for k in range(tau.shape[0]):
            dx, dy = d0x + dvx * tau[k], d0y + dvy * tau[k]
            hit = True
            for a in range(4):
                if not np.abs(ax[a] * dx + ay[a] * dy) < ext[a]:
                    hit = False
                    break
            if hit:
                out[p] = tau[k]
                break
    return out
