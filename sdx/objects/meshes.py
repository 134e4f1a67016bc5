"""Reading object meshes, guessing their units, and making them watertight (or saying why not).

Every problem is raised as `MeshRejected` naming the file and the reason, so that a set with
bad members can skip them and say what it skipped, and `sdx objects check PATH` can explain one.

Example:
    mesh = read_mesh(path)                       # trimesh, file units
    mesh, scale, note = to_metres(mesh, path)    # mm detected -> scale 0.001 and a note
    mesh, repairs = make_watertight(mesh, path)  # or MeshRejected
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from trimesh import grouping

from sdx.errors import UserError

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb", ".gltf", ".off")
"""File types an object folder may hold."""

LARGEST_GRASPABLE_EXTENT = 1.0
"""Objects whose largest bounding-box side exceeds this (m) are not hand-graspable."""
SMALLEST_GRASPABLE_EXTENT = 0.005
"""Objects whose largest side is under this (m) are too small for a hand grasp."""
MILLIMETRE_EXTENT_RANGE = (10.0, 2000.0)
"""A mesh whose largest side, in file units, lies in this range while being over
`LARGEST_GRASPABLE_EXTENT` is read as millimetres (a 1 cm to 2 m object)."""
SMALLEST_VOLUME = 1e-9
"""Watertight meshes enclosing less than this (m^3, 1 mm^3) are rejected as zero-volume."""


class MeshRejected(UserError):
    """A mesh that cannot be an sdx object; `path` and `reason` say which and why."""

    def __init__(self, path: str | Path, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


def read_mesh(path: str | Path) -> trimesh.Trimesh:
    """Read one mesh file as a single triangle mesh in the file's own units.

    Scenes (glTF, multi-part OBJ) are merged into one mesh. Raises `MeshRejected` for an
    unreadable, empty or non-finite file.
    """
    path = Path(path)
    if not path.is_file():
        raise MeshRejected(path, "no such file")
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise MeshRejected(
            path, f"unsupported file type {path.suffix!r}; use one of {', '.join(MESH_SUFFIXES)}"
        )
    try:
        loaded = trimesh.load(str(path), force=None, process=False)
    except Exception as error:  # trimesh raises many types for malformed files
        raise MeshRejected(
            path, f"unreadable mesh file ({type(error).__name__}: {error})"
        ) from None
    if isinstance(loaded, trimesh.Scene):
        parts = (
            [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)] if loaded.geometry else []
        )
        loaded = trimesh.util.concatenate(parts) if parts else trimesh.Trimesh()
    if not isinstance(loaded, trimesh.Trimesh):
        raise MeshRejected(path, f"holds no triangles (read as {type(loaded).__name__})")
    check_finite(loaded, path)
    return loaded


def check_finite(mesh: trimesh.Trimesh, path: str | Path) -> None:
    """Raise `MeshRejected` if the mesh is empty or has NaN or infinite vertices."""
    if len(mesh.faces) == 0 or len(mesh.vertices) == 0:
        raise MeshRejected(path, "empty mesh (no triangles)")
    bad = ~np.isfinite(np.asarray(mesh.vertices)).all(axis=1)
    if bad.any():
        raise MeshRejected(path, f"{int(bad.sum())} vertices are NaN or infinite")


def to_metres(
    mesh: trimesh.Trimesh, path: str | Path, scale: float | None = None
) -> tuple[trimesh.Trimesh, float, str]:
    """Scale a mesh to metres and check that a hand could grasp it.

    Args:
        mesh: in file units.
        scale: file units -> metres; None detects millimetres (see `MILLIMETRE_EXTENT_RANGE`).
    Returns:
        (scaled copy, the scale used, a note for the user or "").
    """
    extent = float(np.max(mesh.extents))
    note = ""
    if scale is None:
        scale = 1.0
        if extent > LARGEST_GRASPABLE_EXTENT:
            low, high = MILLIMETRE_EXTENT_RANGE
            if low <= extent <= high:
                scale = 1e-3
                note = (
                    f"{path}: largest side is {extent:g} units, read as millimetres (scale 0.001)"
                )
            else:
                raise MeshRejected(
                    path,
                    f"largest side is {extent:g} units: not a hand-graspable object in metres, and "
                    f"too {'small' if extent < low else 'large'} to be millimetres; pass --scale "
                    "to say which unit the file uses",
                )
    elif not (np.isfinite(scale) and scale > 0):
        raise MeshRejected(path, f"scale must be a positive number, got {scale}")
    scaled = mesh.copy()
    scaled.apply_scale(scale)
    extent_m = extent * scale
    if extent_m > LARGEST_GRASPABLE_EXTENT:
        raise MeshRejected(
            path,
            f"{extent_m:.3g} m across (scale {scale:g}): not a hand-graspable object "
            f"(limit {LARGEST_GRASPABLE_EXTENT:g} m); pass --scale if the unit is wrong",
        )
    if extent_m < SMALLEST_GRASPABLE_EXTENT:
        raise MeshRejected(
            path,
            f"{extent_m * 1000:.3g} mm across (scale {scale:g}): too small for a hand grasp "
            f"(limit {SMALLEST_GRASPABLE_EXTENT * 1000:g} mm); pass --scale if the unit is wrong",
        )
    return scaled, float(scale), note


def _boundary_loops(mesh: trimesh.Trimesh) -> list[list[int]] | None:
    """Closed loops of boundary edges (each used by one face), or None if they do not close."""
    edges = mesh.edges  # directed, per face
    single = grouping.group_rows(mesh.edges_sorted, require_count=1)
    successors: dict[int, list[int]] = {}
    for a, b in edges[single]:
        successors.setdefault(int(a), []).append(int(b))
    used: set[tuple[int, int]] = set()
    loops = []
    for a, b in edges[single]:
        a, b = int(a), int(b)
        if (a, b) in used:
            continue
        loop, current = [a], b
        used.add((a, b))
        while current != a:
            options = [c for c in successors.get(current, []) if (current, c) not in used]
            if not options:
                return None
            used.add((current, options[0]))
            loop.append(current)
            current = options[0]
        loops.append(loop)
    return loops


def make_watertight(
    mesh: trimesh.Trimesh, path: str | Path, max_hole_edges: int = 64
) -> tuple[trimesh.Trimesh, list[str]]:
    """Repair small defects so the mesh bounds a volume with outward normals.

    Repairs: merge duplicate vertices, drop degenerate and duplicate faces, cut away faces at
    non-manifold edges (where scans pinch, more than two faces share an edge) and close the
    holes this leaves (and any small open hole) with a fan around the hole's centre, then make
    the winding consistent and outward. Holes longer than `max_hole_edges` edges are not
    guessed at: the mesh is rejected.

    Returns:
        (repaired copy, what was repaired, in words). Raises `MeshRejected`.
    """
    repairs: list[str] = []
    mesh = trimesh.Trimesh(np.asarray(mesh.vertices), np.asarray(mesh.faces), process=False)
    # STL stores every triangle's corners separately; merging them is reading, not repairing.
    mesh.merge_vertices()
    keep = mesh.nondegenerate_faces() & mesh.unique_faces()
    if not keep.all():
        repairs.append(f"dropped {int((~keep).sum())} degenerate or duplicate faces")
        mesh.update_faces(keep)
        mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshRejected(path, "zero-area mesh (every face is degenerate)")
    for _ in range(4):
        shared = [g for g in grouping.group_rows(mesh.edges_sorted) if len(g) > 2]
        if shared:
            pinched = np.unique(mesh.edges_face[np.concatenate(shared)])
            keep = np.ones(len(mesh.faces), dtype=bool)
            keep[pinched] = False
            repairs.append(f"cut {len(pinched)} faces at {len(shared)} non-manifold edges")
            mesh.update_faces(keep)
            mesh.remove_unreferenced_vertices()
            if len(mesh.faces) == 0:
                raise MeshRejected(
                    path,
                    f"non-manifold mesh that cannot be repaired: every face touches one of "
                    f"{len(shared)} edges shared by more than two faces",
                )
        loops = _boundary_loops(mesh)
        if loops is None:
            break
        if not loops and not shared:
            break
        if any(len(loop) > max_hole_edges for loop in loops):
            longest = max(len(loop) for loop in loops)
            raise MeshRejected(
                path,
                f"not watertight: a hole of {longest} edges is too large to close without guessing "
                f"the shape (limit {max_hole_edges}); close it in a mesh editor",
            )
        vertices = [np.asarray(mesh.vertices)]
        faces = [np.asarray(mesh.faces)]
        next_vertex = len(mesh.vertices)
        for loop in loops:
            vertices.append(mesh.vertices[loop].mean(axis=0, keepdims=True))
            ring = np.array(loop)
            # Boundary edges run a->b in their face; the patch uses b->a to match orientation.
            faces.append(np.stack([np.roll(ring, -1), ring, np.full(len(ring), next_vertex)], 1))
            next_vertex += 1
        if loops:
            repairs.append(f"closed {len(loops)} holes")
        mesh = trimesh.Trimesh(np.concatenate(vertices), np.concatenate(faces), process=True)
    if not mesh.is_watertight:
        open_edges = len(grouping.group_rows(mesh.edges_sorted, require_count=1))
        shared = sum(1 for g in grouping.group_rows(mesh.edges_sorted) if len(g) > 2)
        raise MeshRejected(
            path,
            f"not watertight and not repairable ({open_edges} open edges, {shared} non-manifold "
            "edges remain)",
        )
    faces_before = np.array(mesh.faces)
    # Per body: a scan of two touching parts can have one part wound inside-out.
    with np.errstate(invalid="ignore", divide="ignore"):  # a zero-volume mesh is rejected below
        trimesh.repair.fix_normals(mesh, multibody=True)
    if not mesh.is_winding_consistent:
        raise MeshRejected(path, "faces cannot be oriented consistently (non-orientable surface)")
    if not np.array_equal(faces_before, mesh.faces):
        repairs.append("oriented faces outward")
    with np.errstate(invalid="ignore", divide="ignore"):
        volume = float(mesh.volume)
    if not np.isfinite(volume) or abs(volume) < SMALLEST_VOLUME:
        raise MeshRejected(
            path, f"zero-volume mesh ({abs(volume) * 1e9:.3g} mm^3 enclosed): nothing to grasp"
        )
    return mesh, repairs
