"""Hand-built ``impl.scene.Scene`` objects for the reference tests (no fixture files needed)."""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from impl.scene.model import (Attenuation, Camera, Image, Light, Lighting, Material, Object, Pbr,
                              Scene, Texture)


def quad_xy(size=1.0, z=0.0):
    """A quad in the plane z = const facing -z (towards a camera at -z), uv (0,0) top-left."""
    s = size / 2
    positions = np.array([[-s, s, z], [s, s, z], [s, -s, z], [-s, -s, z]], float)
    indices = np.array([[0, 1, 2], [0, 2, 3]], np.int32)   # clockwise seen from -z
    normals = np.tile([0.0, 0.0, -1.0], (4, 1))
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    return positions, indices, normals, uvs


def plane_xz(size=1.0):
    """A square in y = 0 facing +y, u along +x, v along -z."""
    s = size / 2
    positions = np.array([[-s, 0, s], [s, 0, s], [s, 0, -s], [-s, 0, -s]], float)
    indices = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    normals = np.tile([0.0, 1.0, 0.0], (4, 1))
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    return positions, indices, normals, uvs


def cube(size=1.0):
    """24-vertex box with outward clockwise faces (detached), face normals."""
    s = size / 2
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1
            v = np.cross(n, u)   # n = u x v numerically
            c = n * s
            quad = [c - u * s - v * s, c - u * s + v * s, c + u * s + v * s, c + u * s - v * s]
            faces.append((np.array(quad), n))
    positions = np.concatenate([q for q, _ in faces])
    normals = np.concatenate([np.tile(n, (4, 1)) for _, n in faces])
    indices = []
    for f in range(6):
        a, b, c, d = 4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 3
        tri = [[a, b, c], [a, c, d]]
        p = positions
        if np.dot(np.cross(p[b] - p[a], p[c] - p[a]), normals[a]) < 0:
            tri = [[a, c, b], [a, d, c]]
        indices += tri
    uvs = np.tile([[0, 0], [1, 0], [1, 1], [0, 1]], (6, 1)).astype(float)
    return positions, np.array(indices, np.int32), normals, uvs


def sphere(radius=1.0, rings=24, segments=48):
    th, ph = np.meshgrid(np.linspace(0, np.pi, rings + 1), np.linspace(0, 2 * np.pi, segments + 1), indexing="ij")
    n = np.stack([np.sin(th) * np.cos(ph), np.cos(th), np.sin(th) * np.sin(ph)], -1).reshape(-1, 3)
    q = np.arange(len(n)).reshape(rings + 1, segments + 1)
    a, b, c, d = q[:-1, :-1], q[:-1, 1:], q[1:, :-1], q[1:, 1:]
    tris = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)])
    p = n * radius
    out = np.einsum("ij,ij->i", np.cross(p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]]),
                    p[tris].mean(axis=1))
    tris = np.where((out < 0)[:, None], tris[:, ::-1], tris)
    area = np.linalg.norm(np.cross(p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]]), axis=1)
    uv = np.stack([ph / (2 * np.pi), th / np.pi], -1).reshape(-1, 2)
    return p, tris[area > 1e-12].astype(np.int32), n, uv


def material(diffuse=(0.8, 0.8, 0.8), specular=(0, 0, 0), shininess=1.0, texture=None, opacity=1.0,
             alpha_cutoff=0.0):
    return Material(np.array(diffuse, float), np.array(specular, float), float(shininess), texture,
                    opacity, alpha_cutoff)


def texture(texels, filter="nearest", wrap="repeat"):
    return Texture(Path("builtin:test"), np.asarray(texels, np.float32), filter, wrap)


def obj(name, mesh, *, position=(0, 0, 0), orientation=None, quaternion=None, scale=(1, 1, 1),
        mat=None, shading="phong", cull="back", with_normals=True, with_uvs=True):
    positions, indices, normals, uvs = mesh
    return Object(name, positions, indices, normals if with_normals else None, uvs if with_uvs else None,
                  np.array(position, float), None if orientation is None else np.array(orientation, float),
                  None if quaternion is None else np.array(quaternion, float),
                  np.broadcast_to(np.array(scale, float), (3,)).copy(), mat or material(), shading, cull)


def camera(position=(0, 0, -5), target=(0, 0, 0), up=(0, 1, 0), orientation=None, fov_x=60.0,
           near=0.1, far=100.0, pixel_aspect=1.0):
    if orientation is not None:
        return Camera(np.array(position, float), None, None, np.array(orientation, float), fov_x, near, far,
                      pixel_aspect)
    return Camera(np.array(position, float), np.array(target, float), np.array(up, float), None, fov_x, near,
                  far, pixel_aspect)


def directional(direction=(0, 0, 1), color=(1, 1, 1), specular=None):
    d = np.array(direction, float)
    return Light("directional", np.array(color, float), np.array(specular if specular is not None else color, float),
                 None, d / np.linalg.norm(d))


def point(position, color=(1, 1, 1), attenuation=("inverse_square", 0.0, 0.0)):
    return Light("point", np.array(color, float), np.array(color, float), np.array(position, float), None,
                 Attenuation(*attenuation))


def spot(position, direction, hotspot, falloff, color=(1, 1, 1), attenuation=("inverse_square", 0.0, 0.0)):
    d = np.array(direction, float)
    return Light("spot", np.array(color, float), np.array(color, float), np.array(position, float),
                 d / np.linalg.norm(d), Attenuation(*attenuation), hotspot, falloff)


def scene(name, objects, *, lights=(), cam=None, width=64, height=48, background=(0, 0, 0), ssaa=1,
          ambient=(0, 0, 0), fog=None, lighting=None, pbr=None, salt=""):
    digest = hashlib.sha256(f"{name}{salt}".encode()).hexdigest()
    return Scene(name, 0, "test scene", Path(f"/nonexistent/{name}.toml"), digest,
                 Image(width, height, np.array(background, float), ssaa), cam or camera(),
                 tuple(objects), tuple(lights), np.array(ambient, float), fog, lighting or Lighting(),
                 pbr, {}, {})


__all__ = ["quad_xy", "plane_xz", "cube", "sphere", "material", "texture", "obj", "camera", "directional",
           "point", "spot", "scene", "Pbr", "Lighting"]


def small_scene(name="tiny", salt="", pbr=None):
    """A textured wall, a front-culled cube and a translucent quad under two lights (ssaa 2)."""
    tex = texture(np.random.default_rng(0).random((4, 4, 3)), "bilinear")
    return scene(name, [obj("wall", quad_xy(8, z=2.0), mat=material((1, 1, 1), texture=tex)),
                        obj("cube", cube(1.0), orientation=(30, 20, 0), cull="front",
                            mat=material((0.2, 0.6, 0.9), specular=(0.5, 0.5, 0.5), shininess=16)),
                        obj("glass", quad_xy(1.0, z=-1.0), position=(0.8, 0.5, 0),
                            mat=material((1, 0, 0), opacity=0.4))],
                 lights=[directional((0.3, -0.5, 1.0)), point((1, 1, -2), (2, 2, 2))],
                 ambient=(0.1, 0.1, 0.1), cam=camera((0, 0, -4)), width=32, height=24, ssaa=2,
                 salt=salt, pbr=pbr)


def pbr_scene(name="tiny_pbr"):
    """A lit sphere with a [pbr] table (direct integrator, 32 spp, 2 images)."""
    return scene(name, [obj("ball", sphere(1.0, 12, 24), mat=material((0.8, 0.5, 0.2)))],
                 lights=[directional((1, -1, 1))], cam=camera((0, 0, -4)), width=24, height=18,
                 pbr=Pbr("direct", 32, 2))
