#!/usr/bin/env python3
"""Writes the generated part of Duality's glTF corpus (tests/corpus.rs): small self-contained
files, each exercising one feature real-world assets carry (scene-semantics.md), with a property
that fails if the feature were ignored. Pure Python (struct, zlib, base64), deterministic.

Run from anywhere: python3 assets/corpus/make_corpus.py
"""
import base64, json, math, os, struct, zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(w, h, rgba):
    """RGBA8 PNG bytes; rgba: list of rows of (r, g, b, a) tuples, row 0 at the top."""
    raw = b"".join(b"\x00" + b"".join(bytes(px) for px in row) for row in rgba)
    def chunk(t, b):
        return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b) & 0xffffffff)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


class Doc:
    """A glTF document whose buffer data accumulate in one binary blob."""

    def __init__(self):
        self.j = {"asset": {"version": "2.0", "generator": "duality assets/corpus/make_corpus.py"},
                  "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                  "accessors": [], "bufferViews": [], "buffers": []}
        self.blob = bytearray()

    def view(self, data, target=None):
        while len(self.blob) % 4:
            self.blob.append(0)
        v = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if target:
            v["target"] = target
        self.blob.extend(data)
        self.j["bufferViews"].append(v)
        return len(self.j["bufferViews"]) - 1

    def accessor(self, values, ctype, atype, normalized=False, minmax=False):
        fmt = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}[ctype]
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[atype]
        size = struct.calcsize(fmt)
        stride = n * size
        pad = (-stride) % 4 if atype != "SCALAR" else 0  # vertex attributes: 4-byte aligned elements
        data = bytearray()
        for v in values:
            data += struct.pack("<" + fmt * n, *(v if n > 1 else [v]))
            data += b"\x00" * pad
        bv = self.view(bytes(data), 34963 if atype == "SCALAR" else 34962)
        if pad:
            self.j["bufferViews"][bv]["byteStride"] = stride + pad
        a = {"bufferView": bv, "componentType": ctype, "count": len(values), "type": atype}
        if normalized:
            a["normalized"] = True
        if minmax:
            cols = list(zip(*[v if n > 1 else [v] for v in values]))
            a["min"] = [min(c) for c in cols]
            a["max"] = [max(c) for c in cols]
        self.j["accessors"].append(a)
        return len(self.j["accessors"]) - 1

    def image(self, data, embed):
        """embed: 'uri' (base64 data URI) or 'view' (GLB binary chunk)."""
        self.j.setdefault("images", [])
        if embed == "uri":
            self.j["images"].append({"uri": "data:image/png;base64," + base64.b64encode(data).decode()})
        else:
            self.j["images"].append({"bufferView": self.view(data), "mimeType": "image/png"})
        return len(self.j["images"]) - 1

    def texture(self, image, nearest=True, wrap=33071):
        self.j.setdefault("samplers", []).append({"magFilter": 9728 if nearest else 9729, "minFilter": 9728 if nearest else 9729,
                                                  "wrapS": wrap, "wrapT": wrap})
        self.j.setdefault("textures", []).append({"source": image, "sampler": len(self.j["samplers"]) - 1})
        return len(self.j["textures"]) - 1

    def material(self, m):
        self.j["materials"].append(m)
        return len(self.j["materials"]) - 1

    def mesh(self, name, attributes, indices, material, node=None):
        prim = {"attributes": attributes, "indices": indices, "material": material}
        self.j["meshes"].append({"name": name, "primitives": [prim]})
        n = dict(node or {})
        n.update({"name": name, "mesh": len(self.j["meshes"]) - 1})
        self.j["nodes"].append(n)
        self.j["scenes"][0]["nodes"].append(len(self.j["nodes"]) - 1)

    def camera(self, position, yfov):
        self.j.setdefault("cameras", []).append({"type": "perspective", "perspective": {"yfov": yfov, "znear": 0.01}})
        self.j["nodes"].append({"name": "camera", "camera": len(self.j["cameras"]) - 1, "translation": list(position)})
        self.j["scenes"][0]["nodes"].append(len(self.j["nodes"]) - 1)

    def extension(self, name, required=False):
        self.j.setdefault("extensionsUsed", [])
        if name not in self.j["extensionsUsed"]:
            self.j["extensionsUsed"].append(name)
        if required:
            self.j.setdefault("extensionsRequired", [])
            if name not in self.j["extensionsRequired"]:
                self.j["extensionsRequired"].append(name)

    def write(self, name, glb=False):
        path = os.path.join(HERE, name)
        if glb:
            while len(self.blob) % 4:
                self.blob.append(0)
            self.j["buffers"] = [{"byteLength": len(self.blob)}]
            js = json.dumps(self.j, separators=(",", ":")).encode()
            js += b" " * ((-len(js)) % 4)
            out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(self.blob))
            out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(self.blob), 0x004E4942) + bytes(self.blob)
            open(path, "wb").write(out)
        else:
            self.j["buffers"] = [{"byteLength": len(self.blob),
                                  "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()}]
            open(path, "w").write(json.dumps(self.j, indent=1) + "\n")
        print("wrote", os.path.relpath(path))


# The view: a 2 × 2 m quad at z = 0 facing +z, uv (0, 0) at its top-left corner (−1, 1); the
# camera 3 m away sees only the quad's middle 1.6 × 1.6 m. Lit by the no-light rule's white
# background of radiance 1, a Lambertian quad of albedo ρ has radiance ρ (its whole front
# hemisphere is sky).
QUAD = [(-1, 1, 0), (1, 1, 0), (1, -1, 0), (-1, -1, 0)]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]
QUAD_IDX = [0, 3, 2, 0, 2, 1]  # counter-clockwise seen from +z
YFOV = 2 * math.atan(0.8 / 3)


def lambert(name, base=(1, 1, 1, 1), baseColorTexture=None, **extra):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base), "metallicFactor": 0.0, "roughnessFactor": 1.0},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}}}
    if baseColorTexture is not None:
        m["pbrMetallicRoughness"]["baseColorTexture"] = baseColorTexture
    m.update(extra)
    return m


def quad_doc(uv1=None, normals=True, tangents=None):
    d = Doc()
    d.extension("KHR_materials_specular")
    attrs = {"POSITION": d.accessor(QUAD, 5126, "VEC3", minmax=True), "TEXCOORD_0": d.accessor(QUAD_UV, 5126, "VEC2")}
    if normals:
        attrs["NORMAL"] = d.accessor([(0, 0, 1)] * 4, 5126, "VEC3")
    if uv1 is not None:
        attrs["TEXCOORD_1"] = d.accessor(uv1, 5126, "VEC2")
    if tangents is not None:
        attrs["TANGENT"] = d.accessor(tangents, 5126, "VEC4")
    return d, attrs, d.accessor(QUAD_IDX, 5123, "SCALAR")


QUADRANTS = [[(230, 25, 25, 255), (25, 230, 25, 255)], [(25, 25, 230, 255), (230, 230, 25, 255)]]  # red green / blue yellow


def texture_transform():
    """A 2 × 2 NEAREST texture (red, green / blue, yellow) moved by KHR_texture_transform offset
    (0.5, 0): the quad's left half shows green, not red."""
    d, attrs, idx = quad_doc()
    d.extension("KHR_texture_transform")
    t = d.texture(d.image(png(2, 2, QUADRANTS), "uri"))
    m = d.material(lambert("moved", baseColorTexture={"index": t, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0.0]}}}))
    d.mesh("quad", attrs, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.write("texture-transform.gltf")


def multi_uv():
    """TEXCOORD_0 spans the whole texture, TEXCOORD_1 only its yellow texel; baseColorTexture reads
    texCoord 1, so the whole quad is yellow."""
    d, attrs, idx = quad_doc(uv1=[(0.75, 0.75)] * 4)
    t = d.texture(d.image(png(2, 2, QUADRANTS), "uri"))
    m = d.material(lambert("second set", baseColorTexture={"index": t, "texCoord": 1}))
    d.mesh("quad", attrs, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.write("multi-uv.gltf")


def alpha_mask():
    """A red quad cut out (alpha 0) in its right half, MASK: the background (1) shows there."""
    d, attrs, idx = quad_doc()
    t = d.texture(d.image(png(2, 1, [[(255, 255, 255, 255), (255, 255, 255, 0)]]), "uri"))
    m = d.material(lambert("cut out", (0.8, 0.1, 0.1, 1.0), baseColorTexture={"index": t}, alphaMode="MASK", alphaCutoff=0.5))
    d.mesh("quad", attrs, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.write("alpha-mask.gltf")


def alpha_blend():
    """A red quad of baseColorFactor alpha 0.25, BLEND: 0.25 · red + 0.75 · background."""
    d, attrs, idx = quad_doc()
    m = d.material(lambert("quarter", (0.8, 0.1, 0.1, 0.25), alphaMode="BLEND"))
    d.mesh("quad", attrs, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.write("alpha-blend.gltf")


def quantized():
    """KHR_mesh_quantization: POSITION as normalized i16 under a node scale of 1, TEXCOORD_0 as
    normalized u16, NORMAL as normalized i8, over the 2 × 2 texture: the four quadrants."""
    d = Doc()
    d.extension("KHR_mesh_quantization", required=True)
    d.extension("KHR_materials_specular")
    q = lambda x: int(round(x * 32767))
    pos = d.accessor([tuple(q(c) for c in p) for p in QUAD], 5122, "VEC3", normalized=True, minmax=True)
    uv = d.accessor([tuple(int(round(c * 65535)) for c in t) for t in QUAD_UV], 5123, "VEC2", normalized=True)
    nrm = d.accessor([(0, 0, 127)] * 4, 5120, "VEC3", normalized=True)
    idx = d.accessor(QUAD_IDX, 5121, "SCALAR")
    t = d.texture(d.image(png(2, 2, QUADRANTS), "uri"))
    m = d.material(lambert("quantized", baseColorTexture={"index": t}))
    # The accessor's min/max are in its component type; the mesh spans [−1, 1] after decoding.
    d.mesh("quad", {"POSITION": pos, "TEXCOORD_0": uv, "NORMAL": nrm}, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.write("quantized.gltf")


def normal_map(glb=False, tangents=True):
    """A quad whose normal map tilts every normal 30° toward image-up (+Y, the bitangent), under a
    sun 60° from the normal toward +Y: with the map cos θ = cos 30°, without it 0.5, with the
    bitangent's sign wrong 0 (radiance ρ/π · E · cos θ, ρ = 0.5, E = 2). With
    TANGENT (+X, w = 1) or without it (MikkTSpace then), and as a GLB with its image in the
    binary chunk."""
    t = [(1, 0, 0, 1)] * 4 if tangents else None
    d, attrs, idx = quad_doc(tangents=t)
    s30, c30 = math.sin(math.radians(30)), math.cos(math.radians(30))
    texel = tuple(int(round((v * 0.5 + 0.5) * 255)) for v in (0.0, s30, c30)) + (255,)
    img = d.image(png(1, 1, [[texel]]), "view" if glb else "uri")
    nt = d.texture(img)
    m = d.material(lambert("tilted", (0.5, 0.5, 0.5, 1.0), normalTexture={"index": nt, "scale": 1.0}))
    d.mesh("quad", attrs, idx, m)
    d.camera((0, 0, 3), YFOV)
    d.extension("KHR_lights_punctual")
    d.j["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "directional", "color": [1, 1, 1], "intensity": 2.0}]}}
    # A directional light shines along its node's −Z; rotated by −60° about X, −Z becomes
    # (0, −sin 60°, −cos 60°): the light comes from (0, sin 60°, cos 60°).
    a = math.radians(60)
    d.j["nodes"].append({"name": "sun", "extensions": {"KHR_lights_punctual": {"light": 0}},
                         "rotation": [math.sin(-a / 2), 0.0, 0.0, math.cos(-a / 2)]})
    d.j["scenes"][0]["nodes"].append(len(d.j["nodes"]) - 1)
    name = "normal-map" + ("" if tangents else "-mikktspace") + (".glb" if glb else ".gltf")
    d.write(name, glb=glb)


if __name__ == "__main__":
    texture_transform()
    multi_uv()
    alpha_mask()
    alpha_blend()
    quantized()
    normal_map()
    normal_map(tangents=False)
    normal_map(glb=True)
