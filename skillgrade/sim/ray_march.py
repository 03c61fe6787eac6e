"""Compiled kernels of the depth camera (DESIGN §4, "Depth camera"; issue 12): the ray march
(the occluders' ray tests are :mod:`skillgrade.sim.occluders`, the stereo check
:mod:`skillgrade.sim.stereo_check`).

Plain loops under ``@numba.njit(cache=True)``, one ray (pixel) at a time; no parallel loops and no
fastmath, so every frame is deterministic. They are exact ports of the numpy code they replaced
(kept in ``tests/sim/reference/camera_ref.py``) and give bit-identical depth:

* the height field is sampled as OpenCV 5's ``cv2.remap`` (``INTER_LINEAR``, float32 image and
  float32 map coordinates, ``BORDER_CONSTANT``) computes it: floor and fraction in float32, then
  two fused multiply-adds along x and one along y (its SIMD path's ``v_fma``), a constant outside
  value when all four taps are off the image and per-tap constants on the border;
* numpy's ``(..., 3) @ (3, 3)`` products are a product and two fused multiply-adds in the order
  of the inner index, which :func:`dot3` reproduces.

Units: metres for points and ray parameters, grid cells for map coordinates, pixels for images.
Rays are scaled to unit camera z, so a ray parameter is the camera-frame depth.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic


def _fused_multiply_add(nb_type, llvm_type):
    """An intrinsic ``a * b + c`` rounded once in ``nb_type``, LLVM's ``llvm.fma``."""

    @intrinsic
    def fma(typingctx, a, b, c):
        sig = nb_type(nb_type, nb_type, nb_type)

        def codegen(context, builder, signature, args):
            fn = builder.module.declare_intrinsic(
                "llvm.fma", [llvm_type], ir.FunctionType(llvm_type, [llvm_type, llvm_type, llvm_type])
            )
            return builder.call(fn, args)

        return sig, codegen

    return fma


_fma32 = _fused_multiply_add(types.float32, ir.FloatType())
_fma64 = _fused_multiply_add(types.float64, ir.DoubleType())


_OUTSIDE = np.float32(-1e3)  # surface height off the map (m): no ray meets it


@numba.njit(cache=True, inline="always")
def dot3(x0: float, x1: float, x2: float, y0: float, y1: float, y2: float) -> float:
    """``x . y`` as numpy's matmul forms it for an inner size of 3 (product, then two FMAs)."""
    return _fma64(x2, y2, _fma64(x1, y1, x0 * y0))


@numba.njit(cache=True, inline="always")
def sample_bilinear(img, mx, my, outside):
    """Bilinear sample (float32) of the float32 image ``img`` at map coordinates ``mx, my``
    (float32, pixel centres at integers), ``outside`` off it: exactly ``cv2.remap`` (module doc)."""
    rows, cols = img.shape
    fx = np.floor(mx)
    fy = np.floor(my)
    ix = int(fx)
    iy = int(fy)
    sx = mx - fx
    sy = my - fy
    if 0 <= ix < cols - 1 and 0 <= iy < rows - 1:
        p00 = img[iy, ix]
        p01 = img[iy, ix + 1]
        p10 = img[iy + 1, ix]
        p11 = img[iy + 1, ix + 1]
    else:
        if ix + 1 < 0 or ix + 1 >= cols + 1 or iy + 1 < 0 or iy + 1 >= rows + 1:
            return outside
        in_x0 = 0 <= ix < cols
        in_x1 = 0 <= ix + 1 < cols
        in_y0 = 0 <= iy < rows
        in_y1 = 0 <= iy + 1 < rows
        p00 = img[iy, ix] if in_x0 and in_y0 else outside
        p01 = img[iy, ix + 1] if in_x1 and in_y0 else outside
        p10 = img[iy + 1, ix] if in_x0 and in_y1 else outside
        p11 = img[iy + 1, ix + 1] if in_x1 and in_y1 else outside
    v0 = _fma32(sx, p01 - p00, p00)
    v1 = _fma32(sx, p11 - p10, p10)
    return _fma32(sy, v1 - v0, v0)


@numba.njit(cache=True, inline="always")
def _gap(z_map, t, ox, oy, oz, bx, by, bz):
    """Height (m) of the ray point at parameter ``t`` above the surface below it."""
    z = sample_bilinear(z_map, np.float32(ox + t * bx), np.float32(oy + t * by), _OUTSIDE)
    return oz + t * bz - np.float64(z)


@numba.njit(cache=True, inline="always")
def _level(travel):
    """Smallest level ``L`` whose radius ``4 * 2**L`` (cells) is at least ``travel`` (cells)."""
    level = 0
    radius = 4
    while travel > radius:
        radius *= 2
        level += 1
    return level


@numba.njit(cache=True)
def ray_levels(dirs, oz, mx0, my0, cell_m, nx, ny, z_top, z_bot, levels):
    """Dilation level of each ray's start bound; -1 for rays that cannot meet the surface.

    A ray of ``dirs`` (n, 3; box frame) that points down and whose path between ``z_top`` and
    ``z_bot`` (m) touches the grid gets the smallest level ``L`` whose dilation radius
    ``4 * 2**L`` cells covers its horizontal travel (+2 cells) over that height range. Writes
    ``levels`` (n,) and returns the largest level (-1 if none).
    """
    top = -1
    for i in range(dirs.shape[0]):
        levels[i] = -1
        dz = dirs[i, 2]
        if not dz < -1e-9:
            continue
        inv = 1.0 / dz
        t_a = (z_top - oz) * inv
        t_b = (z_bot - oz) * inv
        dmx = dirs[i, 0] / cell_m
        dmy = dirs[i, 1] / cell_m
        xa = mx0 + t_a * dmx
        xb = mx0 + t_b * dmx
        ya = my0 + t_a * dmy
        yb = my0 + t_b * dmy
        if (max(xa, xb) < -0.5 or min(xa, xb) > nx - 0.5
                or max(ya, yb) < -0.5 or min(ya, yb) > ny - 0.5):
            continue
        ex = xa - xb
        ey = ya - yb
        travel = math.sqrt(ex * ex + ey * ey) + 2.0
        level = _level(travel)
        if abs(travel - (4 << level)) < 1e-9 * travel or abs(travel - (2 << level)) < 1e-9 * travel:
            level = _level(math.hypot(ex, ey) + 2.0)  # numpy's hypot, where the last bit decides
        levels[i] = level
        top = max(top, level)
    return top


@numba.njit(cache=True)
def _cleared_steps(bounds, ox, oy, oz, bx, by, bz, lo, dt, t_end, inv_step, inv_cells, k_left, nx, ny):
    """March steps from ``lo`` that the dilated bounds prove to stay above the surface.

    A bilinear sample never exceeds its largest tap, and every tap of the samples within the next
    ``k`` steps lies within ``k / inv_cells + 2`` cells of the cell under ``lo``; if the ray is still
    above ``bounds[L]`` there after ``k`` steps (the ray only descends), those ``k`` gaps are
    positive and need not be sampled. Returns ``(k, t_k, past)``: the steps cleared (0 if fewer
    than 2), the ray parameter after them (the same additions as single steps) and whether the
    ray passed ``t_end`` on the way (it then leaves the march, as it would have step by step).
    """
    if k_left < 2:
        return 0, lo, False
    cx = min(max(int(math.floor(ox + lo * bx)), 0), nx - 1)
    cy = min(max(int(math.floor(oy + lo * by)), 0), ny - 1)
    a_lo = oz + lo * bz
    best = 0
    bound = 0.0
    for level in range(bounds.shape[0]):
        reach = ((4 << level) - 2.5) * inv_cells  # steps whose taps stay within the window
        k_reach = k_left if reach >= k_left else int(reach)
        b = np.float64(bounds[level, cy, cx])
        k = min(k_reach, int((a_lo - b) * inv_step) - 1, k_left)
        if k > best:
            best = k
            bound = b
    if best < 2:
        return 0, lo, False
    t = lo
    past = False
    for _ in range(best):
        t = t + dt
        past = past or not t < t_end
    if not oz + t * bz > bound:
        return 0, lo, False
    return best, t, past


_CHUNK = 2048  # rays marched together: their sample chains overlap in the CPU (cache-sized work arrays)


@numba.njit(cache=True)
def march_rays(z_map, bounds, levels, dirs, origin, mx0, my0, cell_m, z_top, z_bot, step_m, n_max,
               t_hit, refine, bracket):
    """Ray parameter (= camera depth, m) of each ray's first crossing of the surface; inf if none.

    ``z_map`` (ny, nx) float32 heights (m); ``bounds[L]`` the map dilated by ``4 * 2**L`` cells
    (upper bounds of the surface, float32); ``levels`` from :func:`ray_levels`. Each ray starts
    1 mm above its bound sampled at its mid-height point (clamped onto the grid), marches down in
    vertical steps of ``step_m`` (at most ``n_max``) until it is below the surface or past
    ``z_bot``, and refines the bracket by 6 bisections and one secant step. Writes ``t_hit`` (n,).
    Without ``refine`` it stops at the coarse brackets: ``t_hit`` is then -1 where a crossing was
    bracketed, and ``bracket[i]`` (n, 4) holds ``lo, hi, g_lo, g_hi`` for :func:`refine_ray`.

    Rays go in chunks, phase by phase (start, march, bisection): within a phase the rays'
    computations are independent, so their memory and branch latencies overlap instead of adding
    up along each ray's chain. Every ray's own arithmetic is the same as one at a time.
    """
    ny, nx = z_map.shape
    ox, oy, oz = mx0, my0, origin[2]
    ray = np.empty(_CHUNK, dtype=np.int64)
    bx = np.empty(_CHUNK)
    by = np.empty(_CHUNK)
    bz = np.empty(_CHUNK)
    t_end = np.empty(_CHUNK)
    dt = np.empty(_CHUNK)
    lo = np.empty(_CHUNK)
    hi = np.empty(_CHUNK)
    g_lo = np.empty(_CHUNK)
    g_hi = np.empty(_CHUNK)
    active = np.empty(_CHUNK, dtype=np.int64)
    found = np.empty(_CHUNK, dtype=np.int64)
    steps = np.empty(_CHUNK, dtype=np.int64)
    inv_cells = np.empty(_CHUNK)  # march steps per cell of horizontal travel
    inv_step = 1.0 / step_m
    g_known = np.empty(_CHUNK, dtype=np.bool_)
    t_hit[:] = np.inf
    i = 0
    n = dirs.shape[0]
    while i < n:
        m = 0
        while i < n and m < _CHUNK:
            if levels[i] >= 0:
                ray[m] = i
                m += 1
            i += 1
        # Start: 1 mm above the ray's upper bound; a start already below the surface (round-off
        # at the bound) is a hit at the start.
        n_act = 0
        n_found = 0
        for j in range(m):
            r = ray[j]
            bz[j] = dirs[r, 2]
            inv = 1.0 / bz[j]
            t_a = (z_top - oz) * inv
            t_end[j] = (z_bot - oz) * inv
            bx[j] = dirs[r, 0] / cell_m
            by[j] = dirs[r, 1] / cell_m
            t_mid = 0.5 * (t_a + t_end[j])
            sx = min(max(ox + t_mid * bx[j], 0.0), nx - 1.0)
            sy = min(max(oy + t_mid * by[j], 0.0), ny - 1.0)
            z_up = np.float64(sample_bilinear(bounds[levels[r]], np.float32(sx), np.float32(sy), _OUTSIDE))
            z_start = min(max(z_up, z_bot) + 1e-3, z_top)
            t0 = (z_start - oz) * inv
            dt[j] = -step_m * inv
            inv_cells[j] = 1.0 / max(dt[j] * max(abs(bx[j]), abs(by[j])), 1e-12)
            lo[j] = t0
            hi[j] = t0
            g0 = _gap(z_map, t0, ox, oy, oz, bx[j], by[j], bz[j])
            if g0 <= 0:
                g_lo[j] = 0.0
                g_hi[j] = 0.0
                found[n_found] = j
                n_found += 1
            else:
                g_lo[j] = g0
                active[n_act] = j
                n_act += 1
        # Coarse march: every active ray advances per pass, by steps its surface bound clears or
        # by one sampled step; rays leave on a hit, past z_bot or after n_max steps.
        for j in range(m):
            steps[j] = 0
            g_known[j] = True
        while n_act > 0:
            keep = 0
            for a in range(n_act):
                j = active[a]
                # Near the surface (the usual case) the tightest bound clears nothing: only rays
                # at least 3 steps above it try to skip.
                cx = min(max(int(math.floor(ox + lo[j] * bx[j])), 0), nx - 1)
                cy = min(max(int(math.floor(oy + lo[j] * by[j])), 0), ny - 1)
                k, t_k, past = 0, lo[j], False
                if (oz + lo[j] * bz[j] - np.float64(bounds[0, cy, cx])) * inv_step >= 3.0:
                    k, t_k, past = _cleared_steps(bounds, ox, oy, oz, bx[j], by[j], bz[j], lo[j], dt[j],
                                                  t_end[j], inv_step, inv_cells[j], n_max - steps[j], nx, ny)
                if k > 0:
                    if not past:
                        lo[j] = t_k
                        g_known[j] = False
                        steps[j] += k
                        if steps[j] < n_max:
                            active[keep] = j
                            keep += 1
                    continue
                t = lo[j] + dt[j]
                steps[j] += 1
                gk = _gap(z_map, t, ox, oy, oz, bx[j], by[j], bz[j])
                if gk <= 0:
                    if not g_known[j]:  # the bracket's upper end was skipped: sample it now
                        g_lo[j] = _gap(z_map, lo[j], ox, oy, oz, bx[j], by[j], bz[j])
                    hi[j] = t
                    g_hi[j] = gk
                    found[n_found] = j
                    n_found += 1
                elif t < t_end[j] and steps[j] < n_max:
                    lo[j] = t
                    g_lo[j] = gk
                    g_known[j] = True
                    active[keep] = j
                    keep += 1
            n_act = keep
        if not refine:  # leave the brackets to the caller (see refine_ray)
            for f in range(n_found):
                j = found[f]
                r = ray[j]
                t_hit[r] = -1.0
                bracket[r, 0], bracket[r, 1], bracket[r, 2], bracket[r, 3] = lo[j], hi[j], g_lo[j], g_hi[j]
            continue
        for _ in range(_BISECTIONS):
            for f in range(n_found):
                j = found[f]
                lo[j], hi[j], g_lo[j], g_hi[j] = _bisect(z_map, lo[j], hi[j], g_lo[j], g_hi[j],
                                                         ox, oy, oz, bx[j], by[j], bz[j])
        for f in range(n_found):
            j = found[f]
            t_hit[ray[j]] = _secant(lo[j], hi[j], g_lo[j], g_hi[j])


_BISECTIONS = 6  # then one secant step in the final bracket


@numba.njit(cache=True, inline="always")
def _bisect(z_map, lo, hi, g_lo, g_hi, ox, oy, oz, bx, by, bz):
    """One bisection of the bracket ``[lo, hi]`` (gaps ``g_lo > 0 >= g_hi``)."""
    mid = 0.5 * (lo + hi)
    gm = _gap(z_map, mid, ox, oy, oz, bx, by, bz)
    under = gm <= 0
    return (lo if under else mid), (mid if under else hi), (g_lo if under else gm), (gm if under else g_hi)


@numba.njit(cache=True, inline="always")
def _secant(lo, hi, g_lo, g_hi):
    """The secant crossing in the final bracket (its middle if the gaps do not decrease)."""
    denom = g_lo - g_hi
    frac = g_lo / denom if denom > 0 else 0.5
    return lo + min(max(frac, 0.0), 1.0) * (hi - lo)


@numba.njit(cache=True)
def refine_ray(z_map, bracket, dirs, i, mx0, my0, oz, cell_m):
    """The crossing (m) of ray ``i`` from the coarse bracket :func:`march_rays` left for it."""
    lo, hi, g_lo, g_hi = bracket[i, 0], bracket[i, 1], bracket[i, 2], bracket[i, 3]
    bx = dirs[i, 0] / cell_m
    by = dirs[i, 1] / cell_m
    bz = dirs[i, 2]
    for _ in range(_BISECTIONS):
        lo, hi, g_lo, g_hi = _bisect(z_map, lo, hi, g_lo, g_hi, mx0, my0, oz, bx, by, bz)
    return _secant(lo, hi, g_lo, g_hi)
