"""What a :class:`~skillgrade.sim.sandbox.SandBox` shows of itself: its surfaces and layers as
read-only copies, and its books of volume and mass (m, m^3, kg). A mixin: the sandbox owns the
arrays (``_intact``, ``_loose``, ``_dense``, ``_tags``) and the ledgers it reads."""

from __future__ import annotations

import numpy as np

from skillgrade.world_model.heightmap import HeightMap


class BoxReadout:
    """The sandbox's read-only views and books."""

    @property
    def heights_m(self) -> np.ndarray:
        """Current surface heights (m above the box floor), a read-only ``(ny, nx)`` copy."""
        return _read_only(self._intact + self._loose)

    @property
    def intact_m(self) -> np.ndarray:
        """Top of the intact material (m), read-only copy."""
        return _read_only(self._intact.copy())

    @property
    def loose_m(self) -> np.ndarray:
        """Loose layer thickness (m), read-only copy."""
        return _read_only(self._loose.copy())

    @property
    def origin_tags(self) -> np.ndarray:
        """The loose layer's origin tags this pass, ``(ny, nx, 6)`` (:mod:`skillgrade.sim.tracer`:
        PUSHED, FAILED, SLID thickness in m, then their first moments of origin x in m^2), read-only copy."""
        return _read_only(self._tags.copy())

    def height_map(self) -> HeightMap:
        """The current surface as a ``HeightMap``."""
        return HeightMap(self.grid, self._intact + self._loose)

    def total_volume_m3(self) -> float:
        """Material volume in the box at intact density (m^3): the intact and loose layers and what
        compaction took out of the columns (its mass stayed in them)."""
        return float((self._intact.sum() + self._loose.sum() + self._dense.sum()) * self.grid.cell_area_m2)

    @property
    def compacted_m(self) -> np.ndarray:
        """Volume compaction has taken out of each column since the fill, as a thickness (m), read-only copy."""
        return _read_only(self._dense.copy())

    def total_mass_kg(self) -> float:
        """Material mass in the box (kg)."""
        return self.total_volume_m3() * self.material.bulk_density_kg_m3

    @property
    def spilled_mass_kg(self) -> float:
        """Mass spilled over the rim since the last fill (kg), outside the box."""
        return self.spilled_volume_m3 * self.material.bulk_density_kg_m3


def _read_only(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a
