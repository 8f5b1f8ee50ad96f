#!/usr/bin/env python3
"""Writes Duality's scenes (glTF 2.0, .gltf + .bin) from code, reproducibly: python3 scenes/make_scenes.py

Standard library only. Every scene is in metres; emission is radiance (W/sr/m^2) as
shared/scene-semantics.md defines; the camera looks along its node's -Z.
"""
import json
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


class Builder:
    def __init__(self):
        self.materials = []
        self.meshes = []   # (name, positions, indices, material)
        self.nodes = []
        self.extensions_used = set()
        self.lights = []
        self.scene_extras = None

    def material(self, name, base=(0.8, 0.8, 0.8), emission=None, double_sided=False):
        m = {
            "name": name,
            "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
            # specularFactor 0: exactly Lambertian (scene-semantics.md).
            "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}},
        }
        self.extensions_used.add("KHR_materials_specular")
        if emission is not None:
            peak = max(emission)
            m["emissiveFactor"] = [e / peak for e in emission]
            if peak > 1.0:
                m["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": peak}
                self.extensions_used.add("KHR_materials_emissive_strength")
        if double_sided:
            m["doubleSided"] = True
        self.materials.append(m)
        return len(self.materials) - 1

    def pbr_material(self, name, base, metallic, roughness, specular=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0],
                                                     "metallicFactor": metallic, "roughnessFactor": roughness}}
        if specular is not None:
            m["extensions"] = {"KHR_materials_specular": {"specularFactor": specular}}
            self.extensions_used.add("KHR_materials_specular")
        self.materials.append(m)
        return len(self.materials) - 1

    def glass_material(self, name, ior=1.5, roughness=0.0, thin=False, base=(1.0, 1.0, 1.0), attenuation=None):
        ext = {"KHR_materials_transmission": {"transmissionFactor": 1.0}, "KHR_materials_ior": {"ior": ior}}
        if not thin:
            vol = {"thicknessFactor": 1.0}
            if attenuation is not None:
                vol["attenuationColor"] = list(attenuation[0])
                vol["attenuationDistance"] = attenuation[1]
            ext["KHR_materials_volume"] = vol
        self.extensions_used.update(ext.keys())
        self.materials.append({"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0],
                               "metallicFactor": 0.0, "roughnessFactor": roughness}, "extensions": ext})
        return len(self.materials) - 1

    def sphere(self, name, centre, radius, material, n_lat=24, n_lon=48):
        """UV sphere with outward winding and NORMALs (smooth shading)."""
        pos, nrm, idx = [], [], []
        for i in range(n_lat + 1):
            th = math.pi * i / n_lat
            for j in range(n_lon + 1):
                ph = 2 * math.pi * j / n_lon
                n = (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
                nrm.append(n)
                pos.append(tuple(c + radius * d for c, d in zip(centre, n)))
        for i in range(n_lat):
            for j in range(n_lon):
                a = i * (n_lon + 1) + j
                b = a + n_lon + 1
                if i != 0:
                    idx.extend([a, b, a + 1])
                if i != n_lat - 1:
                    idx.extend([a + 1, b, b + 1])
        self.meshes.append((name, pos, idx, material, nrm, None))
        self.nodes.append({"name": name, "mesh": len(self.meshes) - 1})

    def textured_quad(self, name, corners, uvs, material):
        """One quad with TEXCOORD_0 (uv (0,0) = the image's top-left)."""
        self.meshes.append((name, list(corners), [0, 1, 2, 0, 2, 3], material, None, list(uvs)))
        self.nodes.append({"name": name, "mesh": len(self.meshes) - 1})

    def texture(self, uri, nearest=False, wrap=10497):
        self.images = getattr(self, "images", [])
        self.samplers = getattr(self, "samplers", [])
        self.textures = getattr(self, "textures", [])
        self.images.append({"uri": uri})
        sampler = {"wrapS": wrap, "wrapT": wrap}
        if nearest:
            sampler["magFilter"] = 9728
            sampler["minFilter"] = 9728
        self.samplers.append(sampler)
        self.textures.append({"source": len(self.images) - 1, "sampler": len(self.samplers) - 1})
        return len(self.textures) - 1

    def mesh(self, name, quads, material):
        """quads: list of 4-corner lists, counter-clockwise seen from the side the normal points to."""
        pos, idx = [], []
        for q in quads:
            base = len(pos)
            pos.extend(q)
            idx.extend([base, base + 1, base + 2, base, base + 2, base + 3])
        self.meshes.append((name, pos, idx, material, None, None))
        self.nodes.append({"name": name, "mesh": len(self.meshes) - 1})

    def camera(self, name, position, target, yfov_deg):
        fwd = norm(sub(target, position))
        right = norm(cross(fwd, (0.0, 1.0, 0.0)))
        up = cross(right, fwd)
        back = tuple(-c for c in fwd)
        # Column-major node matrix: columns are the camera's +X, +Y, +Z axes and position.
        matrix = list(right) + [0.0] + list(up) + [0.0] + list(back) + [0.0] + list(position) + [1.0]
        self.cameras = getattr(self, "cameras", [])
        self.cameras.append({"name": name, "type": "perspective",
                             "perspective": {"yfov": math.radians(yfov_deg), "znear": 0.01}})
        self.nodes.append({"name": name, "camera": len(self.cameras) - 1, "matrix": matrix})

    def point_light(self, name, position, color, intensity):
        self.extensions_used.add("KHR_lights_punctual")
        self.lights.append({"name": name, "type": "point", "color": list(color), "intensity": intensity})
        self.nodes.append({"name": name, "translation": list(position),
                           "extensions": {"KHR_lights_punctual": {"light": len(self.lights) - 1}}})

    def spot_light(self, name, position, direction, color, intensity, inner_deg, outer_deg):
        self.extensions_used.add("KHR_lights_punctual")
        self.lights.append({"name": name, "type": "spot", "color": list(color), "intensity": intensity,
                            "spot": {"innerConeAngle": math.radians(inner_deg), "outerConeAngle": math.radians(outer_deg)}})
        back = norm(tuple(-c for c in direction))
        ref = (0.0, 1.0, 0.0) if abs(back[1]) < 0.9 else (1.0, 0.0, 0.0)
        x = norm(cross(ref, back))
        y = cross(back, x)
        matrix = list(x) + [0.0] + list(y) + [0.0] + list(back) + [0.0] + list(position) + [1.0]
        self.nodes.append({"name": name, "matrix": matrix,
                           "extensions": {"KHR_lights_punctual": {"light": len(self.lights) - 1}}})

    def directional_light(self, name, direction, color, intensity):
        self.extensions_used.add("KHR_lights_punctual")
        self.lights.append({"name": name, "type": "directional", "color": list(color), "intensity": intensity})
        back = norm(tuple(-c for c in direction))  # the node's +Z; the light travels along -Z
        ref = (0.0, 1.0, 0.0) if abs(back[1]) < 0.9 else (1.0, 0.0, 0.0)
        x = norm(cross(ref, back))
        y = cross(back, x)
        matrix = list(x) + [0.0] + list(y) + [0.0] + list(back) + [0.0, 0.0, 0.0, 0.0, 1.0]
        self.nodes.append({"name": name, "matrix": matrix,
                           "extensions": {"KHR_lights_punctual": {"light": len(self.lights) - 1}}})

    def write(self, name):
        out_dir = os.path.join(HERE, name)
        os.makedirs(out_dir, exist_ok=True)
        blob = bytearray()
        buffer_views, accessors, meshes = [], [], []
        for (mname, pos, idx, mat, nrm, uvs) in self.meshes:
            attributes = {}
            if uvs is not None:
                t_off = len(blob)
                for t in uvs:
                    blob += struct.pack("<2f", *t)
                buffer_views.append({"buffer": 0, "byteOffset": t_off, "byteLength": len(blob) - t_off, "target": 34962})
                accessors.append({"bufferView": len(buffer_views) - 1, "componentType": 5126, "count": len(uvs), "type": "VEC2"})
                attributes["TEXCOORD_0"] = len(accessors) - 1
            if nrm is not None:
                n_off = len(blob)
                for n in nrm:
                    blob += struct.pack("<3f", *n)
                buffer_views.append({"buffer": 0, "byteOffset": n_off, "byteLength": len(blob) - n_off, "target": 34962})
                accessors.append({"bufferView": len(buffer_views) - 1, "componentType": 5126, "count": len(nrm), "type": "VEC3"})
                attributes["NORMAL"] = len(accessors) - 1
            p_off = len(blob)
            for p in pos:
                blob += struct.pack("<3f", *p)
            p_len = len(blob) - p_off
            i_off = len(blob)
            for i in idx:
                blob += struct.pack("<I", i)
            i_len = len(blob) - i_off
            buffer_views.append({"buffer": 0, "byteOffset": p_off, "byteLength": p_len, "target": 34962})
            buffer_views.append({"buffer": 0, "byteOffset": i_off, "byteLength": i_len, "target": 34963})
            lo = [min(p[k] for p in pos) for k in range(3)]
            hi = [max(p[k] for p in pos) for k in range(3)]
            accessors.append({"bufferView": len(buffer_views) - 2, "componentType": 5126, "count": len(pos),
                              "type": "VEC3", "min": lo, "max": hi})
            accessors.append({"bufferView": len(buffer_views) - 1, "componentType": 5125, "count": len(idx), "type": "SCALAR"})
            attributes["POSITION"] = len(accessors) - 2
            meshes.append({"name": mname, "primitives": [{"attributes": attributes,
                                                          "indices": len(accessors) - 1, "material": mat, "mode": 4}]})
        doc = {
            "asset": {"version": "2.0", "generator": "duality scenes/make_scenes.py"},
            "scene": 0,
            "scenes": [{"name": name, "nodes": list(range(len(self.nodes)))}],
            "nodes": self.nodes,
            "meshes": meshes,
            "materials": self.materials,
            "accessors": accessors,
            "bufferViews": buffer_views,
            "buffers": [{"uri": name + ".bin", "byteLength": len(blob)}],
        }
        for key in ("images", "samplers", "textures"):
            if getattr(self, key, None):
                doc[key] = getattr(self, key)
        if getattr(self, "cameras", None):
            doc["cameras"] = self.cameras
        if self.lights:
            doc["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        if self.scene_extras:
            doc["scenes"][0]["extras"] = self.scene_extras
        if self.extensions_used:
            doc["extensionsUsed"] = sorted(self.extensions_used)
        with open(os.path.join(out_dir, name + ".bin"), "wb") as f:
            f.write(blob)
        with open(os.path.join(out_dir, name + ".gltf"), "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    l = math.sqrt(sum(x * x for x in a))
    return tuple(x / l for x in a)


def box_quads(corners_bottom, y0, y1):
    """A closed box from its 4 bottom corners (counter-clockwise seen from above) and heights."""
    b = [(x, y0, z) for (x, z) in corners_bottom]
    t = [(x, y1, z) for (x, z) in corners_bottom]
    quads = [[t[0], t[1], t[2], t[3]], [b[3], b[2], b[1], b[0]]]
    for i in range(4):
        j = (i + 1) % 4
        quads.append([b[i], b[j], t[j], t[i]])
    return quads


def rotated_box(cx, cz, sx, sz, angle_deg, y0, y1):
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    pts = []
    for (u, v) in [(-1, -1), (-1, 1), (1, 1), (1, -1)]:
        x, z = u * sx / 2, v * sz / 2
        pts.append((cx + c * x + s * z, cz - s * x + c * z))
    # Counter-clockwise seen from above (+Y) means clockwise in (x, z): keep the order that makes
    # the top face point up.
    return box_quads(pts, y0, y1)


W, H, D = 0.55, 0.55, 0.55  # Cornell box: x in [-W/2, W/2], y in [0, H], z in [-D/2, D/2]; open at +z


def cornell_walls(b, boxes=True):
    white = b.material("white", (0.725, 0.71, 0.68))
    red = b.material("red", (0.63, 0.065, 0.05))
    green = b.material("green", (0.14, 0.45, 0.091))
    x0, x1, z0, z1 = -W / 2, W / 2, -D / 2, D / 2
    b.mesh("floor", [[(x0, 0, z0), (x0, 0, z1), (x1, 0, z1), (x1, 0, z0)]], white)
    b.mesh("ceiling", [[(x0, H, z0), (x1, H, z0), (x1, H, z1), (x0, H, z1)]], white)
    b.mesh("back", [[(x0, 0, z0), (x1, 0, z0), (x1, H, z0), (x0, H, z0)]], white)
    b.mesh("left", [[(x0, 0, z0), (x0, H, z0), (x0, H, z1), (x0, 0, z1)]], red)
    b.mesh("right", [[(x1, 0, z0), (x1, 0, z1), (x1, H, z1), (x1, H, z0)]], green)
    if boxes:
        b.mesh("tall_box", rotated_box(-0.09, -0.08, 0.165, 0.165, 17.0, 0.0, 0.33), white)
        b.mesh("short_box", rotated_box(0.095, 0.09, 0.165, 0.165, -17.0, 0.0, 0.165), white)
    b.camera("camera", (0.0, H / 2, 1.05), (0.0, H / 2, 0.0), 39.3)
    return white


def ceiling_light(b, x_lo, x_hi, z_lo, z_hi, y, radiance):
    light = b.material("light", (0.78, 0.78, 0.78), emission=radiance)
    # Counter-clockwise seen from below: the light faces down.
    b.mesh("light", [[(x_lo, y, z_lo), (x_hi, y, z_lo), (x_hi, y, z_hi), (x_lo, y, z_hi)]], light)


def cornell_box():
    """The Cornell box (after the Cornell program's measured data, in metres): white, red and
    green Lambertian walls, a tall and a short box, and a 0.13 x 0.105 m quad light 1 mm under
    the ceiling."""
    b = Builder()
    cornell_walls(b)
    ceiling_light(b, -0.065, 0.065, -0.0525, 0.0525, H - 0.001, (17.0, 12.0, 4.0))
    b.write("cornell-box")


def point_box():
    """The Cornell box lit by a point light (a delta light) of 0.5 W/sr under the ceiling."""
    b = Builder()
    cornell_walls(b)
    b.point_light("point", (0.0, 0.45, 0.0), (1.0, 0.85, 0.6), 0.5)
    b.write("point-box")


def light_on_wall():
    """A Cornell box whose light, 1 mm under the ceiling, touches the red wall along an edge:
    connections meet in the corner (G -> infinity), the hard case for stability."""
    b = Builder()
    cornell_walls(b)
    ceiling_light(b, -W / 2, -W / 2 + 0.12, -0.06, 0.06, H - 0.001, (12.0, 12.0, 12.0))
    b.write("light-on-wall")


def door_ajar():
    """Veach's door-ajar case: the camera's room is lit only through a door opened 12 degrees;
    the light is on the ceiling of the neighbouring room. Next-event estimation from the camera
    side mostly hits the wall; light subpaths find the gap."""
    b = Builder()
    white = b.material("white", (0.75, 0.75, 0.75))
    wood = b.material("door", (0.55, 0.4, 0.25))
    x0, x1, y1, z0, z1 = -3.0, 2.0, 2.5, -2.0, 2.0
    xw = 0.0  # dividing wall; the lit room is x > 0
    b.mesh("floor", [[(x0, 0, z0), (x0, 0, z1), (x1, 0, z1), (x1, 0, z0)]], white)
    b.mesh("ceiling", [[(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)]], white)
    b.mesh("walls", [
        [(x0, 0, z0), (x1, 0, z0), (x1, y1, z0), (x0, y1, z0)],
        [(x0, 0, z1), (x0, y1, z1), (x1, y1, z1), (x1, 0, z1)],
        [(x0, 0, z0), (x0, y1, z0), (x0, y1, z1), (x0, 0, z1)],
        [(x1, 0, z0), (x1, 0, z1), (x1, y1, z1), (x1, y1, z0)],
    ], white)
    dz0, dz1, dy = -0.45, 0.45, 2.0  # doorway
    b.mesh("dividing_wall", [
        [(xw, 0, z0), (xw, y1, z0), (xw, y1, dz0), (xw, 0, dz0)],
        [(xw, 0, dz1), (xw, y1, dz1), (xw, y1, z1), (xw, 0, z1)],
        [(xw, dy, dz0), (xw, y1, dz0), (xw, y1, dz1), (xw, dy, dz1)],
    ], white)
    a = math.radians(12.0)
    width = dz1 - dz0
    tip = (xw + width * math.sin(a), dz1 - width * math.cos(a))  # hinged at z = dz1, opening into x > 0
    b.mesh("door", [[(xw, 0, dz1), (xw, dy, dz1), (tip[0], dy, tip[1]), (tip[0], 0, tip[1])]], wood)
    ceiling_light(b, 1.0, 1.6, -0.3, 0.3, y1 - 0.001, (40.0, 36.0, 30.0))
    b.camera("camera", (-2.7, 1.3, 1.7), (0.0, 0.9, -0.3), 60.0)
    b.write("door-ajar")


def sun_courtyard():
    """A courtyard under a directional light (the sun, 3 W/m^2): a floor, two walls and a box,
    with hard shadows and a sky left black."""
    b = Builder()
    white = b.material("white", (0.7, 0.7, 0.7))
    blue = b.material("blue", (0.2, 0.3, 0.6))
    b.mesh("floor", [[(-2, 0, -2), (-2, 0, 2), (2, 0, 2), (2, 0, -2)]], white)
    b.mesh("back_wall", [[(-2, 0, -2), (2, 0, -2), (2, 1.5, -2), (-2, 1.5, -2)]], white)
    b.mesh("left_wall", [[(-2, 0, -2), (-2, 1.5, -2), (-2, 1.5, 2), (-2, 0, 2)]], blue)
    b.mesh("box", rotated_box(0.3, -0.4, 0.8, 0.8, 25.0, 0.0, 0.8), white)
    b.directional_light("sun", norm((-0.45, -1.0, -0.6)), (1.0, 0.95, 0.85), 3.0)
    b.camera("camera", (-1.0, 2.3, 4.0), (0.3, 0.2, -0.8), 45.0)
    b.write("sun-courtyard")


def point_or_small_light(b, pos, intensity, area):
    """A point light, or (area=True) a 0.2 m quad facing down at its place, of the same power:
    Le = I / A gives the same on-axis intensity."""
    if area:
        s = 0.1  # half size
        le = intensity / (4 * s * s)
        light = b.material("light", (0.0, 0.0, 0.0), emission=(le, le, le))
        x, y, z = pos
        b.mesh("light", [[(x - s, y, z - s), (x + s, y, z - s), (x + s, y, z + s), (x - s, y, z + s)]], light)
    else:
        b.point_light("point", pos, (1.0, 1.0, 1.0), intensity)


def glass_sphere(area=False):
    """The seed's case: a glass sphere (ior 1.5) on a diffuse plane under a point light, seen by
    a pinhole camera. Path tracing misses the caustic, light tracing cannot show the sphere;
    BDPT has both. With area=True the point light becomes a small quad of the same power."""
    b = Builder()
    white = b.material("plane", (0.8, 0.8, 0.8))
    glass = b.glass_material("glass", ior=1.5)
    b.mesh("plane", [[(-3, 0, -3), (-3, 0, 3), (3, 0, 3), (3, 0, -3)]], white)
    b.sphere("sphere", (0.0, 0.5, 0.0), 0.5, glass, 32, 64)
    point_or_small_light(b, (0.6, 2.2, 0.4), 8.0, area)
    b.camera("camera", (0.0, 1.6, 3.2), (0.0, 0.35, 0.0), 40.0)
    b.write("glass-sphere-area" if area else "glass-sphere")


def mirror_caustic(area=False):
    """The caustic no (s, t) connection can sample: the glass sphere's caustic on the plane, seen
    in a mirror (light -> glass -> glass -> plane -> mirror -> pinhole, L S S D S E). BDPT renders
    the reflected caustic black; vertex merging finds it. With area=True the point light becomes
    a small quad of the same power, so that path tracing can make a reference (slowly)."""
    b = Builder()
    white = b.material("plane", (0.8, 0.8, 0.8))
    glass = b.glass_material("glass", ior=1.5)
    mirror = b.pbr_material("mirror", (0.95, 0.95, 0.95), 1.0, 0.0)
    b.mesh("plane", [[(-3, 0, -3), (-3, 0, 3), (3, 0, 3), (3, 0, -3)]], white)
    b.sphere("sphere", (0.0, 0.5, 0.0), 0.5, glass, 32, 64)
    # A vertical mirror to the left of the sphere, facing +x; the light is on the right, so the
    # caustic falls between sphere and mirror and the mirror shows it beside the sphere's image.
    b.mesh("mirror", [[(-1.3, 0.0, -2.0), (-1.3, 0.0, 1.5), (-1.3, 1.6, 1.5), (-1.3, 1.6, -2.0)]], mirror)
    point_or_small_light(b, (0.9, 2.0, 0.2), 8.0, area)
    b.camera("camera", (1.6, 1.3, 3.2), (-0.7, 0.3, -0.3), 40.0)
    b.write("mirror-caustic-area" if area else "mirror-caustic")


def cornell_spheres():
    """A Cornell box with a glass sphere and a mirror sphere instead of the boxes."""
    b = Builder()
    cornell_walls(b, boxes=False)
    ceiling_light(b, -0.065, 0.065, -0.0525, 0.0525, H - 0.001, (17.0, 12.0, 4.0))
    glass = b.glass_material("glass", ior=1.5)
    mirror = b.pbr_material("mirror", (0.95, 0.95, 0.95), 1.0, 0.0)
    b.sphere("glass_sphere", (0.12, 0.1, 0.08), 0.1, glass)
    b.sphere("mirror_sphere", (-0.1, 0.1, -0.1), 0.1, mirror)
    b.write("cornell-spheres")


def veach_mis():
    """Veach's MIS scene (thesis fig. 9.2): four glossy metal plates, rough to smooth, lit by
    four spherical lights of very different sizes and equal power."""
    b = Builder()
    floor = b.material("floor", (0.4, 0.4, 0.4))
    b.mesh("floor", [[(-4, -1.2, -3), (-4, -1.2, 3), (4, -1.2, 3), (4, -1.2, -3)],
                     [(-4, -1.2, -3), (4, -1.2, -3), (4, 4, -3), (-4, 4, -3)]], floor)
    for k, rough in enumerate([0.5, 0.3, 0.15, 0.05]):
        z = -1.2 + 0.55 * k
        y = -0.2 + 0.28 * k
        tilt = 0.32 - 0.09 * k  # plates face the camera and the lights
        m = b.pbr_material("plate%d" % k, (0.9, 0.9, 0.9), 1.0, rough)
        hw, hd = 1.6, 0.22
        b.mesh("plate%d" % k, [[(-hw, y - tilt * hd, z - hd), (-hw, y + tilt * hd, z + hd), (hw, y + tilt * hd, z + hd), (hw, y - tilt * hd, z - hd)]], m)
    for k, r in enumerate([0.03, 0.1, 0.3, 0.9][::-1]):
        le = 0.8 / (r * r)  # equal power: Φ ∝ Le · r²
        light = b.material("light%d" % k, (0.0, 0.0, 0.0), emission=(le, le, le))
        b.sphere("light%d" % k, (-2.4 + 1.6 * k, 1.9, -2.0), r, light, 12, 24)
    b.camera("camera", (0.0, 1.4, 4.5), (0.0, 0.0, -0.8), 38.0)
    b.write("veach-mis")


def spot_box():
    """The Cornell box lit by a spot light (glTF falloff, 20 to 35 degrees) aimed at the tall box."""
    b = Builder()
    cornell_walls(b)
    b.spot_light("spot", (0.15, 0.5, 0.2), norm((-0.5, -1.0, -0.6)), (1.0, 0.9, 0.8), 1.5, 20.0, 35.0)
    b.write("spot-box")


def write_png(path, width, height, pixel):
    """8-bit RGB PNG from pixel(x, y) -> (r, g, b) in 0..255 (stdlib zlib)."""
    import zlib
    raw = bytearray()
    for y in range(height):
        raw.append(0)
        for x in range(width):
            raw += bytes(pixel(x, y))

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def write_hdr(path, width, height, pixel):
    """Radiance RGBE (.hdr), flat scanlines; pixel(u, v) -> (r, g, b), v = 0 is the top row (+Y)."""
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width))
    for y in range(height):
        for x in range(width):
            r, g, b = pixel((x + 0.5) / width, (y + 0.5) / height)
            m = max(r, g, b)
            if m < 1e-32:
                out += bytes(4)
                continue
            mant, e = math.frexp(m)
            f = mant * 256.0 / m
            out += bytes([int(r * f), int(g * f), int(b * f), e + 128])
    with open(path, "wb") as fh:
        fh.write(out)


def sky_courtyard():
    """The courtyard lit by an environment map alone: a blue sky gradient and a small, bright
    sun (importance sampling matters). Camera "camera" sees the sky; camera "ground" does not."""
    b = Builder()
    white = b.material("white", (0.7, 0.7, 0.7))
    blue = b.material("blue", (0.2, 0.3, 0.6))
    b.mesh("floor", [[(-2, 0, -2), (-2, 0, 2), (2, 0, 2), (2, 0, -2)]], white)
    b.mesh("back_wall", [[(-2, 0, -2), (2, 0, -2), (2, 1.5, -2), (-2, 1.5, -2)]], white)
    b.mesh("left_wall", [[(-2, 0, -2), (-2, 1.5, -2), (-2, 1.5, 2), (-2, 0, 2)]], blue)
    b.mesh("box", rotated_box(0.3, -0.4, 0.8, 0.8, 25.0, 0.0, 0.8), white)
    b.camera("camera", (-1.0, 2.3, 4.0), (0.3, 0.2, -0.8), 45.0)
    b.camera("ground", (0.0, 3.2, 1.2), (0.0, 0.0, -0.2), 50.0)
    b.scene_extras = {"environment": {"uri": "sky.hdr", "strength": 1.0}}
    os.makedirs(os.path.join(HERE, "sky-courtyard"), exist_ok=True)
    sun_u, sun_v = 0.5 + math.atan2(0.45, 0.6) / (2 * math.pi), math.acos(0.8) / math.pi

    def sky(u, v):
        if v > 0.5:
            return (0.05, 0.05, 0.05)  # the ground below the horizon
        if (u - sun_u) ** 2 + (v - sun_v) ** 2 < 0.03 ** 2:
            return (60.0, 55.0, 45.0)  # the sun
        t = v / 0.5
        return (0.3 + 0.5 * t, 0.5 + 0.4 * t, 1.0)

    write_hdr(os.path.join(HERE, "sky-courtyard", "sky.hdr"), 128, 64, sky)
    b.write("sky-courtyard")


def textured_box():
    """The Cornell box with textures: a checkerboard floor (sRGB baseColor, NEAREST, REPEAT
    four times), a back wall with a smooth gradient (bilinear, CLAMP), a rough metal plate
    whose roughness comes from a metallicRoughness map, and a striped emissive light."""
    b = Builder()
    d = os.path.join(HERE, "textured-box")
    os.makedirs(d, exist_ok=True)
    write_png(os.path.join(d, "checker.png"), 8, 8, lambda x, y: (230, 230, 230) if (x + y) % 2 == 0 else (40, 60, 120))
    write_png(os.path.join(d, "gradient.png"), 16, 16, lambda x, y: (255 - 12 * y, 80 + 10 * x, 40 + 13 * y))
    write_png(os.path.join(d, "roughness.png"), 8, 8, lambda x, y: (0, 40 + 200 * (x % 2), 255))
    write_png(os.path.join(d, "stripes.png"), 8, 2, lambda x, y: (255, 255, 255) if x % 2 == 0 else (255, 128, 32))
    white = b.material("white", (0.725, 0.71, 0.68))
    red = b.material("red", (0.63, 0.065, 0.05))
    green = b.material("green", (0.14, 0.45, 0.091))
    x0, x1, z0, z1 = -W / 2, W / 2, -D / 2, D / 2
    checker = b.material("checker", (1.0, 1.0, 1.0))
    b.materials[checker]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": b.texture("checker.png", nearest=True)}
    gradient = b.material("gradient", (0.9, 0.9, 0.9))
    b.materials[gradient]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": b.texture("gradient.png", wrap=33071)}
    plate = b.pbr_material("plate", (0.9, 0.9, 0.9), 1.0, 1.0)
    b.materials[plate]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {"index": b.texture("roughness.png")}
    light = b.material("light", (0.0, 0.0, 0.0), emission=(17.0, 14.0, 10.0))
    b.materials[light]["emissiveTexture"] = {"index": b.texture("stripes.png", nearest=True)}
    b.textured_quad("floor", [(x0, 0, z0), (x0, 0, z1), (x1, 0, z1), (x1, 0, z0)], [(0, 0), (0, 4), (4, 4), (4, 0)], checker)
    b.mesh("ceiling", [[(x0, H, z0), (x1, H, z0), (x1, H, z1), (x0, H, z1)]], white)
    b.textured_quad("back", [(x0, 0, z0), (x1, 0, z0), (x1, H, z0), (x0, H, z0)], [(0, 1), (1, 1), (1, 0), (0, 0)], gradient)
    b.mesh("left", [[(x0, 0, z0), (x0, H, z0), (x0, H, z1), (x0, 0, z1)]], red)
    b.mesh("right", [[(x1, 0, z0), (x1, 0, z1), (x1, H, z1), (x1, H, z0)]], green)
    b.textured_quad("plate", [(-0.2, 0.05, -0.1), (-0.2, 0.05, 0.15), (0.05, 0.2, 0.15), (0.05, 0.2, -0.1)], [(0, 0), (0, 1), (1, 1), (1, 0)], plate)
    ly, lx, lz = H - 0.001, 0.1, 0.06
    b.textured_quad("light", [(-lx, ly, -lz), (lx, ly, -lz), (lx, ly, lz), (-lx, ly, lz)], [(0, 0), (1, 0), (1, 1), (0, 1)], light)
    b.camera("camera", (0.0, H / 2, 1.05), (0.0, H / 2, 0.0), 39.3)
    b.write("textured-box")


SCENES = {"cornell-box": cornell_box, "point-box": point_box, "light-on-wall": light_on_wall, "door-ajar": door_ajar, "sun-courtyard": sun_courtyard, "glass-sphere": glass_sphere,
          "glass-sphere-area": lambda: glass_sphere(area=True), "cornell-spheres": cornell_spheres, "veach-mis": veach_mis, "spot-box": spot_box, "sky-courtyard": sky_courtyard, "textured-box": textured_box,
          "mirror-caustic": mirror_caustic, "mirror-caustic-area": lambda: mirror_caustic(area=True)}

if __name__ == "__main__":
    names = sys.argv[1:] or list(SCENES)
    for n in names:
        SCENES[n]()
        print("wrote scenes/%s" % n)
