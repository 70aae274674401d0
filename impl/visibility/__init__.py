"""Chapter 16: visibility determination above the pixel level.

Modules: :mod:`.view` (camera -> clip matrix), :mod:`.frustum` (outcodes, trivial reject /
accept, box-face clipping, sphere vs world planes, 16.1), :mod:`.bounds` (world AABBs of scene
objects), :mod:`.grid` (16.3), :mod:`.octree` / :mod:`.quadtree` (16.4, listing 16.2, loose
trees), :mod:`.bsp` (triangle BSP, 16.5.1), :mod:`.object_bsp` (object BSP, 16.5.2),
:mod:`.pvs` (ID-buffer PVS, 16.6.1), :mod:`.portal` (portal rendering, 16.6.2),
:mod:`.occlusion_query` (a bounding box rasterised against the z-buffer, visible samples
counted, 16.1.2), :mod:`.occlusion_culling` (occlusion culling front to back with those queries),
:mod:`.split` (static objects cut into pieces along grid lines, node boundaries or BSP planes,
16.3, 16.4, 16.5.2),
:mod:`.debug` (top-down tree maps), :mod:`.select` (``select_objects(scene)``, driven by
the fixture's ``[visibility]`` table) and :mod:`.driver` (``render_scene(scene)``: renders what
``select_objects`` selects with :func:`impl.render.render`).
"""
from impl._lazy import lazy_exports

# Submodules are imported on first use of one of their names (impl._lazy): rendering a fixture
# without a [visibility] table imports only the driver.
__getattr__, __dir__ = lazy_exports(__name__, {
    ".bsp": ("TriangleBSP", "build_triangle_bsp"),
    ".driver": ("render_scene",),
    ".frustum": ("classify_boxes", "frustum_planes", "outcodes", "spheres_visible"),
    ".grid": ("Grid",),
    ".object_bsp": ("ObjectBSP",),
    ".octree": ("Octree", "SpatialTree"),
    ".portal": ("Portal", "PortalGraph"),
    ".pvs": ("compute_pvs",),
    ".quadtree": ("Quadtree",),
    ".select": ("METHOD_KEYS", "Selection", "select_objects"),
    ".view": ("View", "view_from_camera"),
})

__all__ = [
    "METHOD_KEYS", "Grid", "ObjectBSP", "Octree", "Portal", "PortalGraph", "Quadtree",
    "Selection", "SpatialTree", "TriangleBSP", "View", "build_triangle_bsp", "classify_boxes",
    "compute_pvs", "frustum_planes", "outcodes", "render_scene", "select_objects", "spheres_visible",
    "view_from_camera",
]
