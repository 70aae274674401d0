"""impl: *3D Math Primer for Graphics and Game Development* (Dunn & Parberry) in Python.

Conventions, stated once for the whole package (the book's, ch. 2-11 and 15):

=====================  ===================================================================
Handedness             Left-handed: +x right, +y up, +z forward. World: +x east, +z north.
                       The camera looks along +z (camera space: +x right, +y up).
Vectors and matrices   Row vectors multiplied on the left, ``v' = v @ M``; transforms chain
                       left to right (``v @ A @ B`` applies A first). Row i of M is the image
                       of basis vector i. Translation is the last row of a 4x4 / 4x3 matrix.
Positive rotation      Left-hand rule: looking from the positive end of the axis toward the
                       origin, positive angles turn clockwise (8.2.2). Angles are radians in
                       the math API; degrees in scene fixtures.
Euler angles           heading-pitch-bank (intrinsic Y, X, Z), object->inertial; canonical
                       ranges heading, bank in (-pi, pi], pitch in [-pi/2, pi/2]; bank = 0 at
                       gimbal lock (10.3).
Quaternions            ``[w, x, y, z]``. ``book_product(a, b)`` is the book's ``a*b``
                       (= Hamilton ``b a``): "a, then b", like ``M(a) @ M(b)``.
                       ``hamilton_product`` is offered too, named as such (10.4.8).
Front faces            Triangles listed clockwise seen from the front; on screen (y down)
                       clockwise = front-facing (12.6.1, 15.9.1).
Screen / texture       Screen origin top-left, +y down; pixel centres at (i + 0.5, j + 0.5).
                       Texture uv origin top-left (v = 0 is the top row, 15.6).
Images                 ``(H, W, C)`` float arrays, linear RGB, row 0 = top.
Depth buffer           Cleared to "infinitely far"; smaller camera z wins (15.5).
Placement              An object's vertices: ``p_world = (p_model * scale) @ R + position``,
                       R the object->world rotation of its heading-pitch-bank (eq. 10.22) or
                       quaternion (eq. 10.23); normals by ``diag(1/scale) @ R``, renormalised.
Mirroring              A placement with det < 0 (an odd number of negative scales) reverses
                       each triangle's index order, so front faces stay the outside.
Vertex normals         A mesh without normals is drawn faceted: every triangle corner gets
                       the face normal (as Mitsuba's face normals).
Camera                 Rows right, up, forward of the camera->world rotation. Look-at:
                       forward = normalize(target - eye), right = normalize(up x forward),
                       up' = forward x right; or heading-pitch-bank (eq. 10.22).
Spot lights            ``direction`` is where the light travels. A rectangular (pyramid) spot's
                       frame is built like the camera's: x = normalize(up x direction),
                       y = direction x x; its half-angles are per axis of that frame (15.4.2).
Blending               alpha = opacity x texture alpha; layered objects (opacity < 1, or
                       material ``blend`` add / subtract / multiply) are composited after the
                       opaque surfaces in fixture order: ``c = alpha src + (1 - alpha) dst``,
                       ``dst + src``, ``dst - src`` or ``src dst``, clamped to [0, 1] with
                       ``[lighting] clamp`` (15.10).
Render result          ``color``, the G-buffer channels and ``stats`` of
                       :mod:`impl.scene.results` (shared with ``reference``).
Batching               Every math function takes arrays of any leading shape, broadcasts, and
                       keeps float32 as float32; the book's classes wrap those functions.
Errors                 A miss is a result (``t = inf``, a mask), never an exception; malformed
                       input raises ``ValueError`` naming the expected and the actual value.
=====================  ===================================================================

Where the book's text or code is wrong, the corrected form is implemented and a
regression test would fail on the printed form (see tests/chapters).
"""

__version__ = "0.1.0"

# Before any kernel module is imported: cached kernels are stamped with the whole package's
# source, so a change to a helper module recompiles the kernels that inlined it.
from impl._kernel_cache import install as _install_kernel_cache

_install_kernel_cache()
