"""Objects to grasp: named sets, folder sets, mesh preparation and a fast differentiable SDF.

    from sdx.objects import load_object_set, GraspObject

    objects = load_object_set("sdx-25")        # or "sdx-312", or a folder of meshes
    for entry in objects:                      # cheap: id, cls, source; nothing is read
        print(entry.id, entry.cls)
    obj = objects["ycb-013_apple"].load()      # prepared once, then read from the cache
    distance, gradient = obj.sdf(points)       # (..., 3) -> (...), (..., 3), positive outside

See docs/objects.md for the class list, the object frame, units, the cache and the SDF's
measured speed and accuracy.
"""

from sdx._lazy import lazy_exports

_EXPORTS = {
    **dict.fromkeys(
        (
            "BUILTIN_SETS",
            "CLASS_COUNTS",
            "ObjectEntry",
            "ObjectSet",
            "find_object",
            "list_object_sets",
            "load_object_set",
        ),
        "sdx.objects.catalog",
    ),
    **dict.fromkeys(
        ("DEFAULT_DENSITY", "GraspObject", "PrepareConfig"), "sdx.objects.grasp_object"
    ),
    "MeshRejected": "sdx.objects.meshes",
    "SDFGridConfig": "sdx.objects.sdf_grid",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
