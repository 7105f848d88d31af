"""The mesh resolution record, apart from the mesh builders: `vleo mesh`'s parser reads its defaults without
loading trimesh or manifold3d."""

from __future__ import annotations

from dataclasses import dataclass

from vleo.errors import VleoInputError


@dataclass(frozen=True)
class MeshResolution:
    """Mesh resolution (config `mesh:` block): `n_around` facets around every round section, each profile
    segment split into `n_along` pieces along x (the facets are planar, so this is geometry-neutral and
    only shrinks panels)."""

    n_around: int = 192
    n_along: int = 2

    def __post_init__(self):
        if int(self.n_around) != self.n_around or self.n_around < 8:
            raise VleoInputError(f"n_around must be an integer >= 8, got {self.n_around!r}")
        if int(self.n_along) != self.n_along or self.n_along < 1:
            raise VleoInputError(f"n_along must be an integer >= 1, got {self.n_along!r}")

    def doubled(self) -> MeshResolution:
        return MeshResolution(2 * self.n_around, 2 * self.n_along)
