"""Telea inpainting of a float32 image as a numba kernel, bit-identical to ``cv2.inpaint(...,
cv2.INPAINT_TELEA)`` (DESIGN §4, "Processing": the fill of invalid depth and of empty cells).

A line-by-line port of OpenCV 5's ``modules/photo/src/inpaint.cpp`` (``icvInpaint`` with
``icvCalcFMM`` and ``icvTeleaInpaintFMM``, single-channel float): the same fast-marching order, the
same float32/float64 arithmetic in the same order, and its quirks kept (the doubled central
differences of the image gradient, the clamped taps at the image border). OpenCV keeps its narrow band in a sorted linked list whose
insertion walks the band, which costs O(band) per pixel on large holes; here the band is a binary
heap ordered by (arrival time, insertion number), which pops in exactly the same order.

Units: whatever the image holds (:func:`skillgrade.perception.depth_to_heightmap.inpaint_mm`
passes 10 um units); arrival times in pixels.
"""

from __future__ import annotations

import numba
import numpy as np

KNOWN = 0  # known, outside the narrow band
BAND = 1  # the narrow band (known)
INSIDE = 2  # unknown
CHANGE = 3  # the outward march's "reached" mark

_F0 = np.float32(0.0)
_HALF = np.float32(0.5)
_TWO = np.float32(2.0)
_TINY = np.float32(1e-20)
_DIR_FLOOR = np.float32(0.000001)
_T_FAR = np.float32(1.0e6)


# ------------------------------------------------------------------ the narrow band, as a heap
@numba.njit(cache=True)
def _heap_push(key, seq, cell, n, t, number, c):
    """Push cell ``c`` with arrival time ``t`` and insertion ``number``; returns the new size."""
    k = n
    while k > 0:
        parent = (k - 1) >> 1
        if key[parent] < t or (key[parent] == t and seq[parent] < number):
            break
        key[k], seq[k], cell[k] = key[parent], seq[parent], cell[parent]
        k = parent
    key[k], seq[k], cell[k] = t, number, c
    return n + 1


@numba.njit(cache=True)
def _heap_pop(key, seq, cell, n):
    """Remove the earliest (time, insertion) entry, the caller having read ``cell[0]``; new size."""
    n -= 1
    t, number, c = key[n], seq[n], cell[n]
    k = 0
    while True:
        child = 2 * k + 1
        if child >= n:
            break
        if child + 1 < n and (key[child + 1] < key[child]
                              or (key[child + 1] == key[child] and seq[child + 1] < seq[child])):
            child += 1
        if t < key[child] or (t == key[child] and number < seq[child]):
            break
        key[k], seq[k], cell[k] = key[child], seq[child], cell[child]
        k = child
    key[k], seq[k], cell[k] = t, number, c
    return n


# ------------------------------------------------------------------ fast marching
@numba.njit(cache=True, inline="always")
def _solve(i1, j1, i2, j2, f, t):
    """OpenCV's ``FastMarching_solve``: arrival time from two neighbours (double math, float out)."""
    a11 = np.float64(t[i1, j1])
    a22 = np.float64(t[i2, j2])
    m12 = a22 if a11 > a22 else a11
    if f[i1, j1] != INSIDE:
        if f[i2, j2] != INSIDE:
            if abs(a11 - a22) >= 1.0:
                sol = 1 + m12
            else:
                sol = (a11 + a22 + np.sqrt(2 - (a11 - a22) * (a11 - a22))) * 0.5
        else:
            sol = 1 + a11
    elif f[i2, j2] != INSIDE:
        sol = 1 + a22
    else:
        sol = 1 + m12
    return np.float32(sol)


@numba.njit(cache=True, inline="always")
def _arrival(i, j, f, t):
    """OpenCV's ``min4`` of the four quadrant solutions at ``(i, j)``."""
    a = _solve(i - 1, j, i, j - 1, f, t)
    b = _solve(i + 1, j, i, j - 1, f, t)
    c = _solve(i - 1, j, i, j + 1, f, t)
    d = _solve(i + 1, j, i, j + 1, f, t)
    a = b if a > b else a
    c = d if c > d else c
    return c if a > c else a


@numba.njit(cache=True)
def _dilate(src, radius, cross):
    """Binary dilation of a 0/``INSIDE`` uint8 map (a 3 x 3 cross, or a square of ``radius``)."""
    rows, cols = src.shape
    out = np.zeros_like(src)
    for i in range(rows):
        for j in range(cols):
            if src[i, j] == 0:
                continue
            if cross:
                out[i, j] = src[i, j]
                for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1)):
                    if 0 <= i + di < rows and 0 <= j + dj < cols:
                        out[i + di, j + dj] = max(out[i + di, j + dj], src[i, j])
            else:
                for a in range(max(i - radius, 0), min(i + radius + 1, rows)):
                    for b in range(max(j - radius, 0), min(j + radius + 1, cols)):
                        out[a, b] = max(out[a, b], src[i, j])
    return out


@numba.njit(cache=True)
def _zero_border(a):
    a[0, :] = 0
    a[-1, :] = 0
    a[:, 0] = 0
    a[:, -1] = 0


@numba.njit(cache=True)
def _march_outward(out8, t, ring):
    """``icvCalcFMM`` with negate: signed arrival times of the known pixels within the range."""
    erows, ecols = out8.shape
    cap = ring.size + np.count_nonzero(out8)
    key = np.empty(cap, np.float32)
    seq = np.empty(cap, np.int64)
    cell = np.empty(cap, np.int64)
    n = 0
    number = 0
    for c in ring:
        n = _heap_push(key, seq, cell, n, _F0, number, c)
        number += 1
    while n > 0:
        c = cell[0]
        n = _heap_pop(key, seq, cell, n)
        ii, jj = c // ecols, c % ecols
        out8[ii, jj] = CHANGE
        for q in range(4):
            i, j = (ii - 1, jj) if q == 0 else (ii, jj - 1) if q == 1 else (ii + 1, jj) if q == 2 else (ii, jj + 1)
            if i <= 0 or j <= 0 or i >= erows or j >= ecols:
                continue
            if out8[i, j] == INSIDE:
                dist = _arrival(i, j, out8, t)
                t[i, j] = dist
                out8[i, j] = BAND
                n = _heap_push(key, seq, cell, n, dist, number, i * ecols + j)
                number += 1
    for i in range(erows):
        for j in range(ecols):
            if out8[i, j] == CHANGE:
                out8[i, j] = KNOWN
                t[i, j] = -t[i, j]


# ------------------------------------------------------------------ the fill
@numba.njit(cache=True)
def _window(radius):
    """Offsets (di, dj) of the disc of ``radius`` in OpenCV's loop order, and their distance weights."""
    n = 0
    for di in range(-radius, radius + 1):
        for dj in range(-radius, radius + 1):
            if di * di + dj * dj <= radius * radius:
                n += 1
    off = np.empty((n, 2), np.int64)
    dst = np.empty(n, np.float32)
    n = 0
    for di in range(-radius, radius + 1):
        for dj in range(-radius, radius + 1):
            if di * di + dj * dj <= radius * radius:
                off[n, 0], off[n, 1] = di, dj
                ry, rx = np.float32(-di), np.float32(-dj)
                length = rx * rx + ry * ry
                dst[n] = np.float32(1.0 / np.float64(length * np.sqrt(length))) if length > 0 else _F0
                n += 1
    return off, dst


@numba.njit(cache=True, inline="always")
def _telea_value(i, j, order, t, img, off, dst):
    """The Telea estimate at extended pixel ``(i, j)`` from its filled neighbours (float32).

    A pixel counts as filled (OpenCV's ``f != INSIDE``) if it was known from the start
    (``order`` -1) or filled before this one (``order`` below this one's).
    """
    erows, ecols = order.shape
    now = order[i, j]
    if order[i, j + 1] < now:
        if order[i, j - 1] < now:
            gtx = (t[i, j + 1] - t[i, j - 1]) * _HALF
        else:
            gtx = t[i, j + 1] - t[i, j]
    elif order[i, j - 1] < now:
        gtx = t[i, j] - t[i, j - 1]
    else:
        gtx = _F0
    if order[i + 1, j] < now:
        if order[i - 1, j] < now:
            gty = (t[i + 1, j] - t[i - 1, j]) * _HALF
        else:
            gty = t[i + 1, j] - t[i, j]
    elif order[i - 1, j] < now:
        gty = t[i, j] - t[i - 1, j]
    else:
        gty = _F0
    ia = _F0
    jx = _F0
    jy = _F0
    s = _TINY
    t_ij = t[i, j]
    for n in range(off.shape[0]):
        k = i + off[n, 0]
        l = j + off[n, 1]
        if not (k > 0 and l > 0 and k < erows - 1 and l < ecols - 1) or order[k, l] >= now:
            continue
        km = k - 1 + (1 if k == 1 else 0)
        kp = k - 1 - (1 if k == erows - 2 else 0)
        lm = l - 1 + (1 if l == 1 else 0)
        lp = l - 1 - (1 if l == ecols - 2 else 0)
        ry = np.float32(i - k)
        rx = np.float32(j - l)
        lev = np.float32(1.0 / (1.0 + abs(np.float64(t[k, l] - t_ij))))  # fabs() in double, as OpenCV
        d = rx * gtx + ry * gty
        if abs(np.float64(d)) <= 0.01:
            d = _DIR_FLOOR
        w = abs(dst[n] * lev * d)
        if order[k, l + 1] < now:
            if order[k, l - 1] < now:
                gix = (img[km, lp + 1] - img[km, lm - 1]) * _TWO
            else:
                gix = img[km, lp + 1] - img[km, lm]
        elif order[k, l - 1] < now:
            gix = img[km, lp] - img[km, lm - 1]
        else:
            gix = _F0
        if order[k + 1, l] < now:
            if order[k - 1, l] < now:
                giy = (img[kp + 1, lm] - img[km - 1, lm]) * _TWO
            else:
                giy = img[kp + 1, lm] - img[km, lm]
        elif order[k - 1, l] < now:
            giy = img[kp, lm] - img[km - 1, lm]
        else:
            giy = _F0
        ia += w * img[k - 1, l - 1]
        jx -= w * (gix * rx)
        jy -= w * (giy * ry)
        s += w
    return ia / s + (jx + jy) / (np.sqrt(jx * jx + jy * jy) + _TINY)


@numba.njit(cache=True)
def _march_inward(inside, t, ring):
    """The inward fast march (OpenCV's order): sets arrival times ``t``; returns the extended
    pixels in the order they are filled, and each pixel's rank in it (-1 known, large never)."""
    erows, ecols = inside.shape
    n_inside = np.count_nonzero(inside)
    order = np.where(inside == INSIDE, np.int64(n_inside + 1), np.int64(-1))
    filled = np.empty(n_inside, np.int64)
    cap = ring.size + n_inside
    key = np.empty(cap, np.float32)
    seq = np.empty(cap, np.int64)
    cell = np.empty(cap, np.int64)
    n = 0
    number = 0
    for c in ring:
        n = _heap_push(key, seq, cell, n, _F0, number, c)
        number += 1
    f = inside.copy()
    n_filled = 0
    while n > 0:
        c = cell[0]
        n = _heap_pop(key, seq, cell, n)
        ii, jj = c // ecols, c % ecols
        f[ii, jj] = KNOWN
        for q in range(4):
            i, j = (ii - 1, jj) if q == 0 else (ii, jj - 1) if q == 1 else (ii + 1, jj) if q == 2 else (ii, jj + 1)
            if i <= 0 or j <= 0 or i > erows - 1 or j > ecols - 1:
                continue
            if f[i, j] == INSIDE:
                dist = _arrival(i, j, f, t)
                t[i, j] = dist
                order[i, j] = n_filled
                filled[n_filled] = i * ecols + j
                n_filled += 1
                f[i, j] = BAND
                n = _heap_push(key, seq, cell, n, dist, number, i * ecols + j)
                number += 1
    return filled[:n_filled], order


@numba.njit(cache=True)
def _mark_inputs(filled, order, wanted, reach):
    """Close the set of wanted pixels (extended, bool) under "is read by": walking the fill order
    backwards, every pixel filled earlier within ``reach`` of a wanted one is wanted too."""
    erows, ecols = order.shape
    for r in range(filled.size - 1, -1, -1):
        c = filled[r]
        i, j = c // ecols, c % ecols
        if not wanted[i, j]:
            continue
        for k in range(max(i - reach, 0), min(i + reach + 1, erows)):
            for l in range(max(j - reach, 0), min(j + reach + 1, ecols)):
                if 0 <= order[k, l] < r:
                    wanted[k, l] = True


@numba.njit(cache=True)
def inpaint_telea(img, mask, radius, wanted):
    """Telea inpainting of float32 ``img`` where ``mask`` (uint8) is non-zero, in place.

    ``radius`` (px) is OpenCV's ``inpaintRange``, already rounded and clamped to 1..100.
    ``wanted`` (bool, as ``img``) selects the pixels whose fill is needed: the march runs over the
    whole hole (the fill order depends on all of it), but only the wanted pixels and those they
    read, directly or through others, are computed; the rest keep their input values. The
    wanted pixels come out bit-identical to a full fill.
    """
    rows, cols = img.shape
    erows, ecols = rows + 2, cols + 2
    inside = np.zeros((erows, ecols), np.uint8)
    want = np.zeros((erows, ecols), np.bool_)
    for i in range(rows):
        for j in range(cols):
            if mask[i, j] != 0:
                inside[i + 1, j + 1] = INSIDE
                want[i + 1, j + 1] = wanted[i, j]
    t = np.full((erows, ecols), _T_FAR, np.float32)
    band = _dilate(inside, 1, True)
    for i in range(erows):
        for j in range(ecols):
            band[i, j] = band[i, j] - inside[i, j] if band[i, j] > inside[i, j] else 0
    _zero_border(band)
    ring = np.flatnonzero(band.ravel())  # raster order: the band's insertion order
    for c in ring:
        t[c // ecols, c % ecols] = _F0
    # Signed arrival times of the known pixels within the range of the hole (outward march).
    out8 = _dilate(inside, radius, False)
    for i in range(erows):
        for j in range(ecols):
            v = out8[i, j] - inside[i, j] if out8[i, j] > inside[i, j] else 0
            out8[i, j] = v - band[i, j] if v > band[i, j] else 0
    _zero_border(out8)
    _march_outward(out8, t, ring)
    # Inward march; then the fill, in the march's order, of the pixels that are needed.
    filled, order = _march_inward(inside, t, ring)
    _mark_inputs(filled, order, want, radius + 1)
    off, dst = _window(radius)
    for c in filled:
        i, j = c // ecols, c % ecols
        if want[i, j]:
            img[i - 1, j - 1] = _telea_value(i, j, order, t, img, off, dst)
