"""Chapter 16.6.2 portals and 16.3 grid cells on plain arrays (no rendering)."""
import numpy as np
import pytest

from impl.scene.model import Camera
from impl.visibility.frustum import frustum_corners
from impl.visibility.grid import Grid
from impl.visibility.portal import Portal, PortalGraph, Rect, box_rect, polygon_rect
from impl.visibility.view import view_from_camera

# Four rooms in a ring: A (south-west), B (south-east), C (north-west), D (north-east).
ROOMS = {"A": (0, 0), "B": (4, 0), "C": (0, 4), "D": (4, 4)}


def ring_graph(closed=()):
    names = list(ROOMS)
    lo = np.array([[x, 0.0, z] for x, z in ROOMS.values()])
    hi = lo + [4.0, 2.5, 4.0]
    doors = {("A", "B"): [[4, 0, 1], [4, 2, 1], [4, 2, 3], [4, 0, 3]],
             ("A", "C"): [[1, 0, 4], [1, 2, 4], [3, 2, 4], [3, 0, 4]],
             ("B", "D"): [[5, 0, 4], [5, 2, 4], [7, 2, 4], [7, 0, 4]],
             ("C", "D"): [[4, 0, 5], [4, 2, 5], [4, 2, 7], [4, 0, 7]]}
    portals = [Portal(rooms=k, vertices=np.array(v, float), open=k not in closed, name="".join(k))
               for k, v in doors.items()]
    return PortalGraph(names, lo, hi, portals)


def view_at(position, target, fov=90.0):
    cam = Camera(position=np.asarray(position, float), target=np.asarray(target, float),
                 up=np.array([0.0, 1.0, 0.0]), orientation=None, fov_x=fov, near=0.05, far=50.0)
    return view_from_camera(cam, 256, 192)


def test_a_cyclic_graph_terminates_and_unions_the_paths():
    graph = ring_graph()
    result = graph.traverse(view_at([1.0, 1.2, 1.0], [6.0, 1.0, 6.0]))
    assert result.viewer_room == "A" and result.rendered[0] == "A"
    assert set(result.rendered) == {"A", "B", "C", "D"}
    assert len(result.rects["D"]) == 2                     # seen through B and through C
    window = Rect(0, 0, 256, 192)
    parents = result.rects["B"] + result.rects["C"]
    for rect in result.rects["D"]:
        assert window.contains(rect) and any(p.contains(rect) for p in parents)   # never grows


def test_closed_doors_drop_their_edges():
    result = ring_graph(closed=(("A", "B"), ("A", "C"))).traverse(view_at([1.0, 1.2, 1.0], [6.0, 1.0, 6.0]))
    assert result.rendered == ["A"] and result.closed_skipped == 2 and result.considered == []
    only_b = ring_graph(closed=(("A", "C"), ("C", "D"))).traverse(view_at([1.0, 1.2, 1.0], [6.0, 1.0, 6.0]))
    assert "C" not in only_b.rendered and "D" in only_b.rendered


def test_portals_outside_the_frustum_are_skipped():
    result = ring_graph().traverse(view_at([3.0, 1.2, 1.0], [3.0, 1.2, -5.0]))   # facing away
    assert result.rendered == ["A"] and set(result.considered) == {"B", "C"}


def test_screen_rectangles():
    view = view_at([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])       # 90 degrees: x_s = 128 (1 + x/z)
    r = polygon_rect(view, [[-1, -1, 2], [1, -1, 2], [1, 1, 2], [-1, 1, 2]])
    # exact up to rounding of the 4x4 inverse-free projection (1e-9 px)
    assert (r.x0, r.x1, r.y0, r.y1) == pytest.approx((64.0, 192.0, 32.0, 160.0), abs=1e-9)
    assert polygon_rect(view, [[-1, -1, -2], [1, -1, -2], [0, 1, -2]]) is None   # behind
    # A floor quad from behind the eye to z = 2 at y = -1: near and bottom planes cut it; what
    # is left spans z in [4/3, 2] (bottom plane y = -z * 3/4), x in [-1, 1].
    floor = polygon_rect(view, [[-1, -1, -2], [1, -1, -2], [1, -1, 2], [-1, -1, 2]])
    assert (floor.x0, floor.x1, floor.y0, floor.y1) == pytest.approx((32.0, 224.0, 160.0, 192.0))
    assert box_rect(view, [-5, -5, -5], [5, 5, 5]) == Rect(0, 0, 256, 192)         # encloses eye
    assert Rect(0, 0, 10, 10).intersect(Rect(10, 0, 20, 5)) == Rect(10, 0, 10, 5)  # closed
    assert Rect(0, 0, 10, 10).intersect(Rect(11, 0, 20, 5)) is None


def test_grid_query_cells_cover_every_cell_the_frustum_touches():
    view = view_from_camera(Camera(position=np.array([3.0, 1.5, -2.0]), target=np.array([8.0, 0.5, 10.0]),
                                   up=np.array([0.0, 1.0, 0.0]), orientation=None, fov_x=70,
                                   near=0.3, far=15.0), 256, 192)
    grid = Grid(np.array([[-20.0, 0, -20]]), np.array([[-19.5, 1, -19.5]]), cell_size=1.5,
                origin=[-20.0, -20.0], shape=[40, 40])
    corners = frustum_corners(view)
    q = grid.query(corners.min(0), corners.max(0), ring=0)
    rng = np.random.default_rng(0)
    ndc = rng.uniform(-1, 1, (5000, 3))
    homog = np.c_[ndc, np.ones(len(ndc))] @ np.linalg.inv(view.world_to_clip)
    points = homog[:, :3] / homog[:, 3:]
    cells = np.floor((points[:, [0, 2]] - grid.origin) / grid.cell_size).astype(int)
    for axis, (first, last) in enumerate(q.cell_range):
        assert cells[:, axis].min() >= first and cells[:, axis].max() < last
