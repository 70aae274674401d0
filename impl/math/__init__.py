"""impl.math: chapters 2-11 of the book, batched numpy functions plus the book's classes.

Modules (one concept each): ``vector`` (ch 5), ``matrix`` (ch 7, 9), ``transform`` (ch 8),
``classify`` (8.8), ``homogeneous`` (9.4 4x4 matrices), ``euler`` (10.3, 10.6), ``quaternion``
(10.4, 10.6), ``mathutil`` (11.1), ``trig`` (Appendix A). The book's classes on plain floats (about
a microsecond per operation), each in ``<concept>_class``: ``Vector3`` (6.1, ``vector_class``),
``EulerAngles`` (11.2, ``euler_class``), ``Quaternion`` (11.3, ``quaternion_class``),
``RotationMatrix`` (11.4, ``rotation_matrix_class``), ``Matrix4x3`` (11.5, an affine transform:
``affine_class``). Conventions: see the ``impl`` docstring.
"""

from impl._lazy import lazy_exports

# Submodules are imported on first use of one of their names (impl._lazy).
__getattr__, __dir__ = lazy_exports(__name__, {
    '.affine_class': ('Matrix4x3',),
    '.euler_class': ('EulerAngles',),
    '.quaternion_class': ('Quaternion',),
    '.rotation_matrix_class': ('RotationMatrix',),
    '.vector_class': ('Vector3',),
}, submodules=('classify', 'euler', 'homogeneous', 'mathutil', 'matrix', 'quaternion', 'transform', 'trig', 'vector'))

__all__ = [
    "classify", "euler", "homogeneous", "mathutil", "matrix", "quaternion", "transform", "trig", "vector",
    "EulerAngles", "Matrix4x3", "Quaternion", "RotationMatrix", "Vector3",
]
