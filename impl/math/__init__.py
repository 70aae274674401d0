"""impl.math: chapters 2-11 of the book, batched numpy functions plus the book's classes.

Modules (one concept each): ``vector`` (ch 5), ``matrix`` (ch 7, 9), ``transform`` (ch 8),
``classify`` (8.8), ``matrix4`` (9.4 homogeneous), ``euler`` (10.3, 10.6), ``quaternion``
(10.4, 10.6), ``mathutil`` (11.1), ``trig`` (Appendix A). Classes on plain floats (about a microsecond per
operation): ``Vector3`` (6.1), ``EulerAngles`` (11.2), ``Quaternion`` (11.3),
``RotationMatrix`` (11.4), ``Matrix4x3`` (11.5). Conventions: see the ``impl`` docstring.
"""

from impl._lazy import lazy_exports

# Submodules are imported on first use of one of their names (impl._lazy).
__getattr__, __dir__ = lazy_exports(__name__, {
    '.euler_angles': ('EulerAngles',),
    '.matrix4x3': ('Matrix4x3',),
    '.quaternion_class': ('Quaternion',),
    '.rotation_matrix': ('RotationMatrix',),
    '.vector3': ('Vector3',),
}, submodules=('classify', 'euler', 'mathutil', 'matrix', 'matrix4', 'quaternion', 'transform', 'trig', 'vector'))

__all__ = [
    "classify", "euler", "mathutil", "matrix", "matrix4", "quaternion", "transform", "trig", "vector",
    "EulerAngles", "Matrix4x3", "Quaternion", "RotationMatrix", "Vector3",
]
