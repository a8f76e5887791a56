"""The lateral films of the bushings (Sections 5.9 and 6.3 of [1]): triangle meshes of a gear's
face, the steady compressible Reynolds equation by linear finite elements as an affine map of
the chamber pressures, and the four films of a pump with their loads, flows and torque loss."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.lubrication.films import (
        FACES,
        LateralFilms,
        LateralSettings,
        face_outline,
        tip_wall,
    )
    from gearmodel.lubrication.mesh import (
        MESH_SIZES,
        FaceMesh,
        face_mesh,
        triangle_count,
    )
    from gearmodel.lubrication.reynolds import FilmMap, FilmSolver

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
