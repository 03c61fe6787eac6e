"""Desired and initial profiles of the paper's experiments (Fig. 8(g); Sec. III Assumption 1; Sec. V).

Desired profiles (Fig. 8(g)):

- :func:`spline_profile`: profiles 1-3, "cubic spline interpolation between 15 randomly generated
  equidistant points" (seeded; a natural cubic spline, so it adds no slope at the ends);
- :func:`step_profile`: profile 4, one vertical step;
- :func:`staircase_profile`: profile 5, "a series of falling and rising steps";
- :func:`points_profile`: explicit control points, linear between them;
- :func:`flat_profile`.

Initial profiles obey Assumption 1 (never below the desired profile) and reach a requested initial
profile error, the paper's "initial PE of approximately 5.5 cm":

- :func:`offset_initial`: the desired profile raised by the PE;
- :func:`level_initial`: a level surface, as sand smoothed by hand above the target;
- :func:`mound_initial`: the desired profile plus a seeded smooth mound, scaled to the PE;
- :func:`raked_initial`: the desired profile under a thin cover, raked across the grading line
  (the grooves may dip below the desired profile by less than a hand-arranged surface's tolerance).

Every generator samples at caller-given positions ``x_m`` (m) and returns heights in m.
"""

from __future__ import annotations

import numpy as np

from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile


def natural_cubic_spline(knots_x: np.ndarray, knots_z: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Evaluate the natural cubic spline through ``(knots_x, knots_z)`` at ``x``.

    Second derivative zero at both ends; ``x`` outside the knots is held at the end values.
    """
    kx = np.asarray(knots_x, dtype=float)
    kz = np.asarray(knots_z, dtype=float)
    n = kx.size
    if n < 3:
        return np.interp(x, kx, kz)
    h = np.diff(kx)
    # Tridiagonal system for the interior second derivatives m_1..m_{n-2}.
    rhs = 6.0 * (np.diff(kz[1:]) / h[1:] - np.diff(kz[:-1]) / h[:-1])
    diag = 2.0 * (h[:-1] + h[1:])
    off = h[1:-1]
    system = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    m = np.zeros(n)
    m[1:-1] = np.linalg.solve(system, rhs)

    xq = np.clip(np.asarray(x, dtype=float), kx[0], kx[-1])
    i = np.clip(np.searchsorted(kx, xq, side="right") - 1, 0, n - 2)
    t0, t1 = xq - kx[i], kx[i + 1] - xq
    hi = h[i]
    return (
        m[i] * t1**3 / (6 * hi)
        + m[i + 1] * t0**3 / (6 * hi)
        + (kz[i] / hi - m[i] * hi / 6) * t1
        + (kz[i + 1] / hi - m[i + 1] * hi / 6) * t0
    )


def spline_profile(
    x_m: np.ndarray,
    base_height_m: float,
    amplitude_m: float,
    n_points: int = 15,
    seed: int = 0,
) -> Profile:
    """Paper profiles 1-3: a cubic spline through ``n_points`` seeded random equidistant points.

    The control points span the first to the last sample of ``x_m``; their heights are drawn
    uniformly from ``base_height_m +- amplitude_m / 2``.
    """
    x = np.asarray(x_m, dtype=float)
    rng = np.random.default_rng(seed)
    knots_x = np.linspace(x[0], x[-1], n_points)
    knots_z = base_height_m + amplitude_m * (rng.random(n_points) - 0.5)
    return Profile(x, natural_cubic_spline(knots_x, knots_z, x))


def step_profile(x_m: np.ndarray, step_x_m: float, height_before_m: float, height_after_m: float) -> Profile:
    """Paper profile 4: ``height_before_m`` up to ``step_x_m``, ``height_after_m`` beyond (m)."""
    x = np.asarray(x_m, dtype=float)
    return Profile(x, np.where(x < step_x_m, height_before_m, height_after_m))


def staircase_profile(
    x_m: np.ndarray, top_height_m: float, step_height_m: float, steps_down: int, steps_up: int
) -> Profile:
    """Paper profile 5: ``steps_down`` falling steps from ``top_height_m``, then ``steps_up`` rising.

    The profile is split into ``steps_down + steps_up + 1`` treads of equal length; each riser is
    ``step_height_m`` high and vertical.
    """
    x = np.asarray(x_m, dtype=float)
    treads = steps_down + steps_up + 1
    level = np.concatenate([np.arange(steps_down + 1), steps_down - np.arange(1, steps_up + 1)])
    tread = np.minimum(((x - x[0]) / (x[-1] - x[0]) * treads).astype(int), treads - 1)
    return Profile(x, top_height_m - step_height_m * level[tread])


def points_profile(x_m: np.ndarray, points_m: list[tuple[float, float]]) -> Profile:
    """Explicit control points ``[(x, z), ...]`` (m), linear between them, constant beyond."""
    px, pz = np.asarray(points_m, dtype=float).T
    order = np.argsort(px)
    return Profile(np.asarray(x_m, dtype=float), np.interp(x_m, px[order], pz[order]))


def flat_profile(x_m: np.ndarray, height_m: float) -> Profile:
    """A level profile at ``height_m`` (m)."""
    x = np.asarray(x_m, dtype=float)
    return Profile(x, np.full_like(x, height_m))


def offset_initial(desired: Profile, initial_pe_m: float) -> Profile:
    """The desired profile raised by ``initial_pe_m`` (m): PE is exactly that offset."""
    return desired.shifted(initial_pe_m)


def level_initial(desired: Profile, initial_pe_m: float) -> Profile:
    """The level surface above ``desired`` whose PE is ``initial_pe_m`` (m).

    For a level height h, PE^2 = (h - mean z)^2 + var z, so h = mean z + sqrt(PE^2 - var z).

    Raises:
        ValueError: when no level surface with that PE lies above the whole desired profile.
    """
    z = desired.z_m
    spread = initial_pe_m**2 - z.var()
    height = z.mean() + np.sqrt(spread) if spread >= 0 else -np.inf
    if height < z.max():
        lowest = profile_error(flat_profile(desired.x_m, z.max()), desired)
        raise ValueError(
            f"a level initial surface above the desired profile has PE >= {lowest * 1e3:.1f} mm; "
            f"{initial_pe_m * 1e3:.1f} mm was requested"
        )
    return flat_profile(desired.x_m, float(height))


def mound_initial(
    desired: Profile, initial_pe_m: float, seed: int = 0, n_bumps: int = 4, min_cover_m: float = 0.005
) -> Profile:
    """The desired profile plus a seeded smooth mound, scaled to PE ``initial_pe_m`` (m).

    The mound is ``min_cover_m`` (m) everywhere plus ``n_bumps`` Gaussian bumps of random position,
    width and weight, scaled so that the PE equals ``initial_pe_m`` exactly.

    Raises:
        ValueError: when ``initial_pe_m`` does not exceed ``min_cover_m``.
    """
    if initial_pe_m <= min_cover_m:
        raise ValueError(f"initial PE {initial_pe_m} m must exceed the minimum cover {min_cover_m} m")
    rng = np.random.default_rng(seed)
    x = desired.x_m
    span = desired.length_m
    centres = x[0] + span * rng.random(n_bumps)
    widths = span * (0.08 + 0.17 * rng.random(n_bumps))
    weights = 0.5 + rng.random(n_bumps)
    bumps = (weights * np.exp(-0.5 * ((x[:, None] - centres) / widths) ** 2)).sum(axis=1)
    # PE of cover + s * bumps is sqrt(mean((c + s b)^2)); solve the quadratic for the scale s.
    a, b, c = np.mean(bumps**2), 2 * min_cover_m * np.mean(bumps), min_cover_m**2 - initial_pe_m**2
    scale = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return Profile(x, desired.z_m + min_cover_m + scale * bumps)


def raked_initial(
    desired: Profile, cover_m: float, groove_depth_m: float, groove_width_m: float, groove_spacing_m: float
) -> Profile:
    """The desired profile under a cover of ``cover_m`` (m), with rake grooves across the grading line.

    A rake drawn across the line leaves parallel grooves ``groove_spacing_m`` (m) apart (the tine
    pitch), the first half a pitch from the profile's start, as many as fit whole. Each groove is
    ``groove_width_m`` (m) wide at the surface and ``groove_depth_m`` (m) deep below the cover: a
    flat bottom half as wide, and straight flanks. A groove deeper than the cover dips below the
    desired profile.

    Raises:
        ValueError: when a size is not positive, or the grooves are wider than their pitch.
    """
    if min(cover_m, groove_depth_m, groove_width_m, groove_spacing_m) <= 0:
        raise ValueError("cover, groove depth, width and spacing must be positive")
    if groove_width_m > groove_spacing_m:
        raise ValueError(f"grooves {groove_width_m} m wide do not fit a pitch of {groove_spacing_m} m")
    x = desired.x_m
    count = int((desired.length_m - groove_spacing_m / 2 - groove_width_m / 2) // groove_spacing_m) + 1
    centres = x[0] + groove_spacing_m * (0.5 + np.arange(max(count, 0)))
    half = groove_width_m / 2
    # depth fraction: 1 over the flat bottom (|x - c| <= w/4), falling linearly to 0 at |x - c| = w/2
    nearest = np.min(np.abs(x[:, None] - centres[None, :]), axis=1, initial=np.inf)
    fraction = np.clip((half - nearest) / (half / 2), 0.0, 1.0)
    return Profile(x, desired.z_m + cover_m - groove_depth_m * fraction)
