"""The force the sand exerts on the grading plate, assembled from three mechanisms (DESIGN §4).

Geometry (``skillgrade.world_model.tool``): the plate rises from its trailing lower edge
``p_control`` forward, towards the travel direction +x, at ``theta`` above the horizontal. Its
soil-facing side is the *underside*, whose outward normal into the soil is ``(sin theta, 0,
-cos theta)``; the trailing lower edge is the cutting edge.

1. **Plate contact.** Where the underside presses material it cannot cut away (below the repose
   line through the cutting edge; see :mod:`skillgrade.sim.plate_cut` for what is pressed and what
   is cut), the sand pushes on it with Bekker's pressure at the plastic sinkage each cell has
   reached, less Wong's unloading line where the plate has risen since, capped by the bearing
   capacity with Vesic's shape and load-inclination factors (:mod:`skillgrade.sim.plate_contact`).
   Per unit plate area the normal pressure ``p`` acts on the tool along ``(-sin theta, 0, cos
   theta)`` and sliding friction ``tan(delta) p`` acts against the plate's motion along its
   surface, ``-(cos theta, 0, sin theta)`` for +x travel: ``fx = -N (sin theta + tan delta cos
   theta)``, ``fz = N (cos theta - tan delta sin theta)``. A low angle presses a longer contact
   (``depth / tan theta``), hence more force (paper Sec. V-A.2); lowering the angle onto the pile
   trapped under the plate deepens its sinkage (the peaks of Fig. 6).
2. **Cutting wedge** (Reece/McKyes, :mod:`skillgrade.sim.earthmoving`) through the layer of depth
   ``d`` the cutting edge passes (Bekker's bulldozing resistance, summed with the compaction
   resistance of 1 as in his wheel theory). How the rake angle maps: measured through the soil,
   the underside makes ``theta`` with the horizontal ahead, so the geometric rake of the plate
   face is ``alpha = pi - theta`` (an overhanging face). For it ``D = sin(theta - delta) cot(beta +
   phi) - cos(theta - delta)`` is positive only if ``beta < theta - delta - phi``: below ``theta =
   delta + phi`` (55 deg for S2) the face cannot lift a wedge, and just above it the admissible
   wedges are so thin that their force is large (S2, 3 cm deep: 807 N at 60 deg). The cut material
   then stays under the plate as a boundary wedge (Hettiaratchi & Reece 1967,
   :mod:`skillgrade.sim.boundary_wedge`): a dead body pushed by the underside, sliding on its base
   and failing the soil ahead along a front face whose angle needs the least push. By the
   upper-bound theorem the mechanism needing the smaller horizontal force governs. The surcharge
   is the pile's weight over the wedge. On the plate face the resultant acts at (rake + friction)
   from the horizontal; the boundary wedge pushes on the underside within its friction cone (so
   the plate is pushed back and up, never pulled down). The layer the plate pushes is at most as
   deep as its front edge stands; what stands higher passes over it.
3. **Pile drag.** The pile beyond the wedge slides on the ground: ``M g tan(phi)`` against the
   travel (DESIGN §4), times the share of friction the plate's advance has mobilised (the
   sandbox's slip, Janosi-Hanamoto): it builds up over the first centimetre of advance, stays
   while the plate stops and goes as it backs off.

Inertia is below 1 N at 5-30 mm/s and is ignored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from skillgrade.sim.boundary_wedge import boundary_wedge_load
from skillgrade.sim.earthmoving import G_M_S2, WedgeForce, mckyes_force
from skillgrade.sim.materials import Material
from skillgrade.sim.plate_contact import bearing_factors
from skillgrade.sim.summation import block_sum, pairwise_sum


@dataclass(frozen=True)
class ContactForce:
    """Force of the material ON the tool, box frame (N).

    For +x travel the horizontal resistance ``fx_n`` is negative and the support ``fz_n`` positive.
    """

    fx_n: float = 0.0
    fy_n: float = 0.0
    fz_n: float = 0.0

    @property
    def magnitude_n(self) -> float:
        """Euclidean norm (N)."""
        return math.sqrt(self.fx_n**2 + self.fy_n**2 + self.fz_n**2)

    def __add__(self, other: ContactForce) -> ContactForce:
        return ContactForce(self.fx_n + other.fx_n, self.fy_n + other.fy_n, self.fz_n + other.fz_n)

    def scaled(self, k: float) -> ContactForce:
        return ContactForce(self.fx_n * k, self.fy_n * k, self.fz_n * k)

    def to_dict(self) -> dict[str, float]:
        return {"fx_n": self.fx_n, "fy_n": self.fy_n, "fz_n": self.fz_n}


@dataclass(frozen=True)
class ForceBreakdown:
    """The three mechanisms' contributions (N) and the inputs they used."""

    plate: ContactForce
    wedge: ContactForce
    drag: ContactForce
    contact_area_m2: float
    cut_depth_m: float
    pile_mass_kg: float

    @property
    def total(self) -> ContactForce:
        return self.plate + self.wedge + self.drag


def plate_contact_force(
    penetration_m: np.ndarray,
    plastic_m: np.ndarray,
    theta_rad: float,
    cell_m: float,
    material: Material,
    width_m: float,
    travel_sign: float = 1.0,
) -> tuple[ContactForce, float]:
    """Bekker/bearing force (N) on the plate from each footprint cell's penetration and plastic
    sinkage (m, :func:`bekker_normal_load`).

    Args:
        penetration_m: ``(rows, cols)`` depth of the plate below each cell's reference (m; < 0 above).
        plastic_m: ``(rows, cols)`` plastic sinkage each cell has reached (m), 0 where never pressed.
        theta_rad: plate angle (rad). cell_m: cell edge (m). width_m: plate width (m).
        travel_sign: +1 for +x travel (friction direction).
    Returns:
        The force and the contact area along the plate (m^2).
    """
    normal, n_cells = bekker_normal_load(
        np.ascontiguousarray(penetration_m, dtype=float), np.ascontiguousarray(plastic_m, dtype=float),
        cell_m, max(math.cos(theta_rad), 1e-3), width_m, *bekker_constants(material),
    )
    return plate_force_from_load(normal, n_cells, theta_rad, cell_m, material, travel_sign)


def bekker_constants(material: Material) -> tuple[float, ...]:
    """The material's scalars of :func:`bekker_normal_load`: Bekker's n, k_c, k_phi, Wong's
    unloading k_0 and A_u, the cohesion (Pa), the unit weight (N/m^3), Vesic's N_c, N_q and N_gamma,
    and tan(delta) (the load's inclination on the plate)."""
    n_c, n_q, n_gamma = bearing_factors(material.friction_angle_rad)
    return (
        material.bekker_n, material.bekker_kc, material.bekker_kphi, material.unload_k0, material.unload_au,
        material.cohesion_pa, material.unit_weight_n_m3, n_c, n_q, n_gamma,
        math.tan(material.tool_friction_angle_rad),
    )


def plate_force_from_load(
    normal_n: float, n_cells: int, theta_rad: float, cell_m: float, material: Material, travel_sign: float = 1.0,
    psi_rad: float = 0.0,
) -> tuple[ContactForce, float]:
    """The plate force (N) and contact area (m^2) of a normal load ``normal_n`` (N) over ``n_cells``
    footprint cells: the pressure along the underside's normal ``(-sin theta cos psi, -sin theta sin
    psi, cos theta)`` (``psi_rad``: the plate's yaw, rad), sliding friction and adhesion against the
    motion along x."""
    if n_cells == 0:
        return ContactForce(), 0.0
    area = n_cells * (cell_m * cell_m / max(math.cos(theta_rad), 1e-3))
    tan_d = math.tan(material.tool_friction_angle_rad)
    s, c = math.sin(theta_rad), math.cos(theta_rad)
    tangential = normal_n * tan_d + material.adhesion_pa * area
    fz = normal_n * c - travel_sign * tangential * s
    if psi_rad == 0.0:
        return ContactForce(-normal_n * s - travel_sign * tangential * c, 0.0, fz), area
    fx = -normal_n * s * math.cos(psi_rad) - travel_sign * tangential * c
    return ContactForce(fx, -normal_n * s * math.sin(psi_rad), fz), area


@numba.njit(cache=True)
def bearing_cap_pa(b_m, l_m, cohesion_pa, unit_weight, n_c, n_q, n_gamma, tan_load, tan_phi):
    """Bearing capacity (Pa) of a surface footing ``b_m`` x ``l_m`` (m, ``b_m <= l_m``) under a load
    inclined by ``atan(tan_load)`` from its normal towards ``b_m`` (:mod:`skillgrade.sim.plate_contact`)."""
    ratio = b_m / max(l_m, 1e-9)
    m = (2.0 + ratio) / (1.0 + ratio)
    i_q = max(1.0 - tan_load, 0.0) ** m
    i_gamma = max(1.0 - tan_load, 0.0) ** (m + 1.0)
    i_c = i_q - (1.0 - i_q) / (n_c * tan_phi)
    s_c = 1.0 + ratio * n_q / n_c
    s_gamma = 1.0 - 0.4 * ratio
    return cohesion_pa * n_c * s_c * max(i_c, 0.0) + 0.5 * unit_weight * b_m * n_gamma * s_gamma * i_gamma


@numba.njit(cache=True)
def bekker_normal_load(
    penetration, plastic, cell_m, cos_t, width_m, n, k_c, k_phi, k_0, a_u, cohesion_pa, unit_weight,
    n_c, n_q, n_gamma, tan_delta,
):
    """Normal load (N) on the plate and how many footprint cells carry it.

    Per cell (Wong's repetitive loading, :mod:`skillgrade.sim.plate_contact`): the virgin pressure
    ``k z_u^n`` at its plastic sinkage ``z_u`` (``plastic``, m), less the unloading line's
    ``k_u (z_u - z)`` where the plate stands ``z_u - z`` above it (``penetration`` z, m), with
    ``k_u = k_0 + A_u z_u``; never below zero, never above the bearing capacity of the patch.
    ``cos_t`` is the plate angle's cosine, floored at 1e-3, ``width_m`` the plate width (m).
    """
    rows, cols = plastic.shape
    patch = 0
    rows_touching = 0
    for i in range(rows):
        row_cells = 0
        for j in range(cols):
            if plastic[i, j] > 0 and penetration[i, j] > 0:
                row_cells += 1
        patch += row_cells
        if row_cells:
            rows_touching += 1
    if patch == 0:
        return 0.0, 0
    # Contact length along the plate, and Bekker's b = smaller patch dimension.
    length_m = patch / max(rows_touching, 1) * cell_m / cos_t
    b = min(width_m, length_m)
    cap = bearing_cap_pa(
        b, max(width_m, length_m), cohesion_pa, unit_weight, n_c, n_q, n_gamma, tan_delta,
        (n_q - 1.0) / n_c if n_c > 0 else 1.0,
    )
    k = k_c / max(b, 1e-6) + k_phi
    p = np.empty(rows * cols)
    m = 0
    for i in range(rows):
        for j in range(cols):
            z_u = plastic[i, j]
            if z_u > 0:
                pressure = min(k * z_u**n, cap) - (k_0 + a_u * z_u) * max(z_u - penetration[i, j], 0.0)
                if pressure > 0:
                    p[m] = pressure
                    m += 1
    if m == 0:
        return 0.0, 0
    return pairwise_sum(p, 0, m, 1) * (cell_m * cell_m / cos_t), m


def wedge_force(
    theta_rad: float, depth_m: float, width_m: float, material: Material, surcharge_pa: float,
    plate_length_m: float = math.inf,
) -> ContactForce:
    """Cutting-wedge force (N) on the plate for cut depth ``depth_m`` (m); see the module docstring.

    The layer the plate can push is at most as deep as its front edge stands above the cutting edge
    (``plate_length_m`` (m) times ``sin theta``); what stands higher passes over the plate.
    """
    if depth_m <= 0:
        return ContactForce()
    g = material.unit_weight_n_m3
    phi = material.friction_angle_rad
    delta = material.tool_friction_angle_rad
    # The plate face (rake pi - theta) lifts a wedge only for failure angles below
    # theta - delta - phi (D > 0); the search starts at 0.5 deg, so skip the table otherwise.
    if theta_rad - delta - phi > math.radians(0.5):
        on_plate = mckyes_force(
            math.pi - theta_rad, delta, phi, depth_m, width_m, g,
            material.cohesion_pa, material.adhesion_pa, surcharge_pa,
        )
    else:
        on_plate = WedgeForce(math.inf, math.nan, math.inf, math.inf)
    pushed_m = min(depth_m, plate_length_m * math.sin(theta_rad)) if theta_rad > 0 else 0.0
    normal, _ = boundary_wedge_load(
        theta_rad, pushed_m, width_m, phi, delta, material.cohesion_pa, g, surcharge_pa
    )
    sled = sled_load(theta_rad, pushed_m, width_m, material, plate_length_m)
    body = underside_load(min(normal, sled), theta_rad, material)
    if on_plate.horizontal_n <= -body.fx_n:
        f, angle = on_plate.force_n, math.pi - theta_rad + material.tool_friction_angle_rad
        return ContactForce(-f * math.sin(angle), 0.0, -f * math.cos(angle))
    return body


def sled_load(
    theta_rad: float, depth_m: float, width_m: float, material: Material, plate_length_m: float = math.inf
) -> float:
    """Normal load (N) of the plate riding over the layer it meets instead of pushing it, the mechanism
    a flat plate takes where a boundary wedge would jam: the underside in contact over the layer
    (``depth_m / sin theta`` along it, at most the plate's length) pressing it by its depth, at
    Bekker's pressure capped by the bearing capacity of that patch. It vanishes with the depth."""
    if depth_m <= 0 or theta_rad <= 0:
        return 0.0
    length_m = min(depth_m / math.sin(theta_rad), plate_length_m)
    n_c, n_q, n_gamma = bearing_factors(material.friction_angle_rad)
    b, l = min(width_m, length_m), max(width_m, length_m)
    cap = bearing_cap_pa(
        b, l, material.cohesion_pa, material.unit_weight_n_m3, n_c, n_q, n_gamma,
        math.tan(material.tool_friction_angle_rad), (n_q - 1) / n_c,
    )
    k = material.bekker_kc / max(b, 1e-6) + material.bekker_kphi
    return min(k * depth_m**material.bekker_n, cap) * width_m * length_m


def underside_load(normal_n: float, theta_rad: float, material: Material) -> ContactForce:
    """Force ON the plate (N) of a normal underside load ``normal_n`` (N) with sliding friction
    ``tan(delta)`` against +x travel: ``fx = -N (sin + tan delta cos)``, ``fz = N (cos - tan delta sin)``."""
    if not normal_n > 0:
        return ContactForce()
    t = math.tan(material.tool_friction_angle_rad)
    s, c = math.sin(theta_rad), math.cos(theta_rad)
    return ContactForce(-normal_n * (s + t * c), 0.0, normal_n * (c - t * s))


def drag_force(pile_mass_kg: float, material: Material, travel_sign: float = 1.0) -> ContactForce:
    """Sliding resistance (N) of a pile of ``pile_mass_kg`` (kg) pushed along the ground."""
    return ContactForce(-travel_sign * pile_mass_kg * G_M_S2 * math.tan(material.friction_angle_rad))


def cut_and_pile_forces(
    theta_rad: float, depth_m: float, rise_m: np.ndarray, cell_m: float, material: Material,
    width_m: float, travel_sign: float = 1.0, plate_length_m: float = math.inf,
) -> tuple[ContactForce, ContactForce]:
    """The wedge (with the pile over it as surcharge) and the drag of the pile beyond it (N).

    ``rise_m`` is the pile: material above the pre-pass surface from the cutting edge forward,
    rows of the tool's band by columns of ``cell_m`` (m). The wedge is about
    ``d (cot psi + cot(45 deg - phi/2))`` long; only the pile beyond it slides on the ground as a
    body (DESIGN §4): what lies over the wedge is its surcharge already, and counting it twice
    would double its weight.
    """
    over_wedge, beyond = split_pile(np.ascontiguousarray(rise_m, dtype=float), wedge_cells(depth_m, cell_m, material))
    return wedge_and_drag(theta_rad, depth_m, over_wedge, beyond, cell_m, material, width_m, travel_sign, plate_length_m)


def wedge_length_factor(material: Material) -> float:
    """The wedge's length per metre of cut depth (-): ``cot psi + cot(45 deg - phi/2)``."""
    psi, phi = material.repose_angle_rad, material.friction_angle_rad
    return 1 / math.tan(psi) + 1 / math.tan(math.pi / 4 - phi / 2)


def wedge_cells(depth_m: float, cell_m: float, material: Material) -> int:
    """How many cells (at least one) of the pile ahead of the edge lie over the cutting wedge."""
    return max(1, int(math.ceil(depth_m * wedge_length_factor(material) / cell_m)))


def wedge_and_drag(
    theta_rad: float, depth_m: float, over_wedge_m: float, beyond_m: float, cell_m: float, material: Material,
    width_m: float, travel_sign: float = 1.0, plate_length_m: float = math.inf,
) -> tuple[ContactForce, ContactForce]:
    """The wedge force under the pile's mean height ``over_wedge_m`` (m) over it, and the drag of
    the pile beyond it (``beyond_m``: m x cells), in N."""
    surcharge = over_wedge_m * material.unit_weight_n_m3
    wedge = wedge_force(theta_rad, depth_m, width_m, material, surcharge, plate_length_m)
    beyond_kg = beyond_m * (material.bulk_density_kg_m3 * (cell_m * cell_m))
    return wedge, drag_force(beyond_kg, material, travel_sign)


@numba.njit(cache=True)
def split_pile(rise_m, wedge_cells):
    """Mean pile height (m) over the first ``wedge_cells`` columns, and the pile beyond them (m x
    cells), summed as NumPy would (:mod:`skillgrade.sim.summation`)."""
    rows, cols = rise_m.shape
    nw = min(wedge_cells, cols)
    scratch = np.empty(min(rows * cols, 8192))
    mean = block_sum(rise_m, 0, rows, 0, nw, scratch) / (rows * nw)
    return mean, block_sum(rise_m, 0, rows, nw, cols, scratch)


@numba.njit(cache=True)
def pile_rise(intact, loose, pre_pass, r0, r1, c0, c1, rise):
    """Material above the pre-pass surface (m) over rows ``r0:r1`` and columns ``c0:c1`` of the
    box layers, into ``rise``; returns its sum (m x cells)."""
    for i in range(r1 - r0):
        for j in range(c1 - c0):
            r, c = r0 + i, c0 + j
            rise[i, j] = max((intact[r, c] + loose[r, c]) - pre_pass[r, c], 0.0)
    return block_sum(rise, 0, r1 - r0, 0, c1 - c0, np.empty(0))


@numba.njit(cache=True)
def pile_rise_rows(intact, loose, pre_pass, r0, first, ends, rise):
    """:func:`pile_rise` row by row, for a yawed plate's footprint: row ``i`` from column
    ``first[i]`` (its cutting edge) to ``ends[i]`` (exclusive) into ``rise[i, :]``, zero past it;
    returns the sum (m x cells)."""
    for i in range(first.size):
        r = r0 + i
        for j in range(ends[i] - first[i]):
            c = first[i] + j
            rise[i, j] = max((intact[r, c] + loose[r, c]) - pre_pass[r, c], 0.0)
    return block_sum(rise, 0, rise.shape[0], 0, rise.shape[1], np.empty(0))
