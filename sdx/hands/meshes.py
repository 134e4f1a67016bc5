"""Mesh collisions of hand links: reading them from a URDF, and what sdx builds from them.

A vendor URDF gives each link a collision mesh. sdx reads it (OBJ, STL, PLY, GLB, DAE: what
trimesh reads), applies the URDF's `scale`, and builds, once per mesh and cached on disk:

- a grid SDF of the mesh (`MESH_SDF`: the object grid's design, 4 mm nodes refined to 1 mm
  near the surface), which the hand queries for exact-primitive work: object points inside the
  hand, self-penetration, the metrics. Within 0.2 mm of Warp's exact distance near the surface
  on the meshes tried; the tests check it against analytic twins and trimesh to 0.3 mm;
- a sphere cover fitted to the mesh (`fit_spheres`): spheres inscribed in the mesh, centred on
  an interior lattice and grown to the surface, chosen greedily until every surface sample lies
  within `COVER_TOLERANCE` of a sphere (at most `COVER_MAX_SPHERES`); the largest distance left
  is the cover's stated error;
- the even surface samples the hand model takes of it, at each spacing asked for (their
  farthest-point thinning was most of a mesh hand's load time).

The shape sdx uses is each collision mesh's convex hull. That is what the simulators that judge
the grasps collide with (PhysX cannot simulate a moving triangle mesh, MuJoCo collides with the
hull of a mesh geom), and it is robust where vendor meshes are open or inconsistently wound, as
many are. A concave link is given as several collision meshes in the URDF, one per convex part.

Example:
    mesh = load_link_mesh(urdf_path, "link_3.0_tip", "meshes/tip.obj", (1, 1, 1))
    geometry = mesh_geometry(mesh)     # .grid, .sphere_centres, .sphere_radii, .cover_error
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import trimesh

from sdx.errors import ConfigError
from sdx.objects.sdf_grid import SDFGrid, SDFGridConfig

MESH_SDF = SDFGridConfig(accuracy_band=0.01, padding=0.01)
"""Grid of a link mesh: an object's (4 mm nodes, refined to 1 mm where the corner models
disagree by 0.8 mm) with a narrower band and margin; within 0.2 mm of Warp's exact distance
near the surface on the hulls tried (a 1,400-face fingertip, an 84 x 55 x 113 mm palm)."""
COVER_TOLERANCE = 0.002
"""A surface sample within this distance (m) of some sphere counts as covered."""
COVER_MAX_SPHERES = 40
"""Most spheres fitted to one mesh (self-collision costs the square of the hand's count)."""
COVER_SAMPLE_SPACING = 0.0015
"""Spacing (m) of the surface samples the cover is fitted to and its error measured on (wider
on large links, so that there are at most `COVER_SAMPLES`)."""
COVER_SAMPLES = 3000
"""Most surface samples per mesh for the cover (the fit's cost is samples x candidates)."""
COVER_CANDIDATES = 6000
"""About this many interior lattice points are tried as sphere centres per mesh."""
LARGEST_LINK = 0.5
"""A link mesh wider than this (m) is taken to be in the wrong units."""
SMALLEST_LINK = 0.0005
"""A link mesh narrower than this (m) in every direction is taken to be in the wrong units."""
_CACHE_VERSION = 3


@dataclass(frozen=True, eq=False)
class LinkMesh:
    """The convex hull of one collision mesh of a link, in metres, in its collision element's frame."""

    filename: str
    """The filename as the URDF writes it."""
    path: Path
    """The file it was read from."""
    vertices: np.ndarray
    """(V, 3) float64 metres, the URDF's scale applied."""
    faces: np.ndarray
    """(F, 3) int64."""

    @functools.cached_property
    def key(self) -> str:
        """Hex digest of the geometry and the build settings: the cache key."""
        digest = hashlib.sha256()
        digest.update(np.ascontiguousarray(self.vertices, dtype=np.float64).tobytes())
        digest.update(np.ascontiguousarray(self.faces, dtype=np.int64).tobytes())
        settings = {
            "version": _CACHE_VERSION,
            "sdf": asdict(MESH_SDF),
            "cover": [
                COVER_TOLERANCE,
                COVER_MAX_SPHERES,
                COVER_SAMPLE_SPACING,
                COVER_SAMPLES,
                COVER_CANDIDATES,
            ],
        }
        digest.update(json.dumps(settings, sort_keys=True).encode())
        return digest.hexdigest()

    @functools.cached_property
    def trimesh(self) -> trimesh.Trimesh:
        return trimesh.Trimesh(self.vertices, self.faces, process=False)

    @property
    def bounding_radius(self) -> float:
        """Radius (m) of the smallest origin-centred sphere that holds the mesh."""
        return float(np.linalg.norm(self.vertices, axis=1).max())


def resolve_mesh_path(urdf_path: Path, filename: str, package_root: Path | None) -> Path | None:
    """The file a URDF mesh filename names, or None.

    Relative names are relative to the URDF's folder; `file://` is stripped; `package://PKG/rest`
    is looked for first as `package_root/PKG/rest` and `package_root/rest`, then, from the URDF's
    folder up, as `A/rest` for a folder A named PKG and as `A/PKG/rest`.
    """
    name = filename.removeprefix("file://")
    if not name.startswith("package://"):
        path = Path(name) if Path(name).is_absolute() else urdf_path.parent / name
        return path.resolve() if path.is_file() else None
    package, _, rest = name.removeprefix("package://").partition("/")
    tries = [package_root / package / rest, package_root / rest] if package_root else []
    for root in urdf_path.resolve().parents:
        tries += ([root / rest] if root.name == package else []) + [root / package / rest]
    return next((p.resolve() for p in tries if p.is_file()), None)


def load_link_mesh(
    urdf_path: Path,
    link: str,
    filename: str,
    scale: tuple[float, float, float],
    package_root: Path | None = None,
) -> LinkMesh:
    """Read one link's collision mesh, or raise a ConfigError naming the file, link and fix."""
    where = f"{urdf_path}: link {link!r}"
    path = resolve_mesh_path(urdf_path, filename, package_root)
    if path is None:
        hint = (
            "give the folder that holds the package as `package_root` in the hand.yaml"
            if filename.startswith("package://")
            else "fix the path (relative to the URDF)"
        )
        raise ConfigError(f"{where} refers to mesh {filename!r}, which does not exist; {hint}.")
    try:
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as error:
        raise ConfigError(
            f"{where}: mesh {path} could not be read ({type(error).__name__}: {error}); "
            "export it as OBJ or STL."
        ) from error
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ConfigError(f"{where}: mesh {path} has no triangles; export the link's surface.")
    vertices = np.asarray(loaded.vertices, dtype=np.float64) * np.asarray(scale, dtype=np.float64)
    if not np.isfinite(vertices).all():
        raise ConfigError(f"{where}: mesh {path} has non-finite vertices; re-export it.")
    extent = vertices.max(0) - vertices.min(0)
    if extent.max() > LARGEST_LINK:
        raise ConfigError(
            f"{where}: mesh {path} is {extent.max():.3g} m across with scale {list(scale)}; its "
            'units look like millimetres: set scale="0.001 0.001 0.001" on the <mesh>.'
        )
    if extent.max() < SMALLEST_LINK:
        raise ConfigError(
            f"{where}: mesh {path} is {extent.max():.3g} m across with scale {list(scale)}; "
            "fix the <mesh> scale so the mesh is in metres."
        )
    hull = trimesh.Trimesh(vertices, np.asarray(loaded.faces)).convex_hull
    if hull.volume <= SMALLEST_LINK**3:
        raise ConfigError(f"{where}: mesh {path} is flat (no volume); give the link a solid mesh.")
    return LinkMesh(
        filename=filename,
        path=path,
        vertices=np.asarray(hull.vertices, dtype=np.float64),
        faces=np.asarray(hull.faces, dtype=np.int64),
    )


@dataclass(frozen=True)
class MeshGeometry:
    """What sdx builds from a link mesh (see the module docstring)."""

    grid: SDFGrid
    sphere_centres: np.ndarray
    """(K, 3) m, in the mesh's frame."""
    sphere_radii: np.ndarray
    """(K,) m."""
    cover_error: float
    """Largest distance (m) from a surface sample to the union of the spheres."""


SHARP_EDGE_ANGLE = np.radians(30.0)
"""Edges between faces that meet at more than this angle are sharp (a box's, not a tessellated
curve's)."""


def sharp_edges(mesh: LinkMesh) -> np.ndarray:
    """(E, 2, 3) end points of the mesh's sharp edges."""
    shape = mesh.trimesh
    sharp = shape.face_adjacency_angles > SHARP_EDGE_ANGLE
    return shape.vertices[shape.face_adjacency_edges[sharp]]


def _distance_to_segments(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """(N,) distance from each point (N, 3) to the nearest segment (E, 2, 3); inf with none."""
    out = np.full(len(points), np.inf)
    if len(segments) == 0:
        return out
    start, direction = segments[:, 0], segments[:, 1] - segments[:, 0]
    length2 = np.maximum((direction * direction).sum(-1), 1e-24)
    for lo in range(0, len(points), 2048):
        rel = points[lo : lo + 2048, None] - start[None]  # (n, E, 3)
        t = np.clip((rel * direction).sum(-1) / length2, 0.0, 1.0)
        gap = rel - t[..., None] * direction
        out[lo : lo + 2048] = np.sqrt((gap * gap).sum(-1).min(1))
    return out


def mesh_surface(
    mesh: LinkMesh, spacing: float, clearance: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Even surface samples about `spacing` apart, with outward normals: (N, 3), (N, 3); with
    `clearance` (m), none closer than that to a sharp edge (where the normal is undefined)."""
    from sdx.objects.sampling import sample_surface_even

    def build() -> dict[str, np.ndarray]:
        count = int(np.clip(np.ceil(mesh.trimesh.area / spacing**2), 8, 20000))
        points, normals = sample_surface_even(mesh.trimesh, count, seed=0)
        if clearance > 0:
            keep = _distance_to_segments(points, sharp_edges(mesh)) >= clearance
            points, normals = points[keep], normals[keep]
        return {"points": points, "normals": normals}

    # Sampling is most of a mesh hand's load time (the farthest-point thinning), so it is
    # stored like the geometry: a hand loads three spacings of every mesh.
    key = hashlib.sha256(f"{mesh.key} {spacing!r} {clearance!r}".encode()).hexdigest()
    samples = _stored(
        "hand-mesh-samples",
        key,
        build,
        lambda arrays: (np.asarray(arrays["points"]), np.asarray(arrays["normals"])),
        {"mesh": str(mesh.path), "spacing": spacing, "clearance": clearance},
    )
    return samples[0].copy(), samples[1].copy()


def mesh_edge_points(mesh: LinkMesh, spacing: float) -> np.ndarray:
    """(N, 3) points at most `spacing` apart along the sharp edges, and the vertices."""
    parts = [mesh.vertices]
    for a, b in sharp_edges(mesh):
        count = max(2, int(np.ceil(np.linalg.norm(b - a) / spacing)) + 1)
        parts.append(a + np.linspace(0.0, 1.0, count)[:, None] * (b - a))
    return np.unique(np.round(np.concatenate(parts), 12), axis=0)


def fit_spheres(
    mesh: LinkMesh,
    tolerance: float = COVER_TOLERANCE,
    max_spheres: int = COVER_MAX_SPHERES,
) -> tuple[np.ndarray, np.ndarray, float]:
    """Spheres inside `mesh` covering its surface to `tolerance`: centres (K, 3), radii (K,), error.

    Candidates are the interior points of a lattice (about `COVER_CANDIDATES`), each the centre
    of the largest sphere inside the mesh there (radius = its depth). Greedily, the candidate
    that brings the most uncovered surface samples within `tolerance` is kept, until all are
    covered or `max_spheres` are kept. The error is the largest distance from a surface sample
    to the union of the kept spheres (0 when a sample lies inside one).
    """
    from sdx.objects.exact import ExactMeshDistance

    exact = ExactMeshDistance(mesh.trimesh)
    low, high = mesh.vertices.min(0), mesh.vertices.max(0)
    step = max(float(np.cbrt(np.prod(high - low) / COVER_CANDIDATES)), 2e-4)
    axes = [np.arange(lo + step / 2, hi, step) for lo, hi in zip(low, high, strict=True)]
    lattice = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    depth = -exact.query(lattice)[0]
    centres, radii = lattice[depth > 0], depth[depth > 0]
    spacing = max(COVER_SAMPLE_SPACING, float(np.sqrt(mesh.trimesh.area / COVER_SAMPLES)))
    samples = mesh_surface(mesh, spacing)[0]
    if len(centres) == 0:  # thinner than the lattice: one sphere at the centre of mass
        centres = mesh.trimesh.center_mass[None]
        radii = np.maximum(-exact.query(centres)[0], 1e-4)
    from scipy.spatial.distance import cdist

    gap = (cdist(samples, centres) - radii[None]).astype(np.float32)  # (S, C)
    covers = gap <= tolerance
    uncovered = np.ones(len(samples), dtype=bool)
    chosen: list[int] = []
    while uncovered.any() and len(chosen) < max_spheres:
        gain = covers[uncovered].sum(0)
        best = int(np.argmax(gain))
        if gain[best] == 0:
            break
        chosen.append(best)
        uncovered &= ~covers[:, best]
    error = float(np.clip(gap[:, chosen].min(1), 0.0, None).max())
    return centres[chosen], radii[chosen], error


_STORED: dict[tuple[str, str], Any] = {}
"""What `_stored` returned, by (kind, key), for this process."""


def _stored(
    kind: str, key: str, build: Callable[[], dict[str, np.ndarray]], parse: Callable, meta: dict
):
    """`parse(arrays)` of one cache entry: from this process, else from the disk cache
    (`$SDX_CACHE`), else built, stored and parsed as a later read would be. An entry that does
    not parse is rebuilt."""
    from sdx.objects.cache import entry_path, read_entry, write_entry

    if (kind, key) not in _STORED:
        path = entry_path(kind, key)
        hit = read_entry(path)
        value = None
        if hit is not None:
            try:
                value = parse(hit[0])
            except (KeyError, ValueError):
                value = None
        if value is None:
            arrays = build()
            try:
                write_entry(path, arrays, meta)
            except OSError:
                pass  # a read-only cache only costs the rebuild next time
            value = parse(arrays)
        _STORED[(kind, key)] = value
    return _STORED[(kind, key)]


def _build_geometry(mesh: LinkMesh) -> dict[str, np.ndarray]:
    from sdx.objects.sdf_grid import build_sdf_grid

    centres, radii, error = fit_spheres(mesh)
    arrays = build_sdf_grid(mesh.trimesh, MESH_SDF).to_arrays()
    arrays.update(sphere_centres=centres, sphere_radii=radii, cover_error=np.array(error))
    return arrays


def _parse_geometry(arrays: dict[str, np.ndarray]) -> MeshGeometry:
    # From the stored arrays also when just built: the store rounds the grid's gradients.
    return MeshGeometry(
        SDFGrid.from_arrays(arrays),
        np.asarray(arrays["sphere_centres"]),
        np.asarray(arrays["sphere_radii"]),
        float(arrays["cover_error"]),
    )


def mesh_geometry(mesh: LinkMesh) -> MeshGeometry:
    """The grid SDF and sphere cover of `mesh`, from the cache (`$SDX_CACHE`) or built (1-3 s)."""
    return _stored(
        "hand-mesh",
        mesh.key,
        lambda: _build_geometry(mesh),
        _parse_geometry,
        {"mesh": str(mesh.path)},
    )


def mesh_distance(mesh: LinkMesh, points: np.ndarray) -> np.ndarray:
    """Signed distance (N,) (m, negative inside) of numpy points (N, 3) to `mesh`, from its grid."""
    import torch

    from sdx.objects.sdf import GridSDF

    field = GridSDF(mesh_geometry(mesh).grid)
    return field(torch.as_tensor(points, dtype=torch.float64))[0].numpy()
