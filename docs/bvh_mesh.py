#!/usr/bin/env python3
"""Writes a bumpy sphere of about N triangles as a GLB, the mesh the BVH build rate is quoted on:
    python3 docs/bvh_mesh.py OUT.glb [TRIANGLES]   (default 2 000 000)
then `duality info OUT.glb` prints the build time, SAH cost and M triangles/s. Uniformly sized
triangles over a closed, uneven surface, as a scanned model has them."""
import array, json, math, struct, sys

out = sys.argv[1]
want = int(sys.argv[2]) if len(sys.argv) > 2 else 2_000_000
lat = max(2, int(round(math.sqrt(want / 4))))  # 2 * lat * (2 lat) triangles
lon = 2 * lat
pos = array.array("f")
for i in range(lat + 1):
    th = math.pi * i / lat
    st, ct = math.sin(th), math.cos(th)
    for j in range(lon + 1):
        ph = 2 * math.pi * j / lon
        r = 1.0 + 0.08 * math.sin(7 * th) * math.sin(5 * ph) + 0.03 * math.sin(23 * th + 3 * ph)
        pos.extend((r * st * math.cos(ph), r * ct, r * st * math.sin(ph)))
idx = array.array("I")
for i in range(lat):
    for j in range(lon):
        a = i * (lon + 1) + j
        b = a + lon + 1
        idx.extend((a, b, a + 1, a + 1, b, b + 1))
pb, ib = pos.tobytes(), idx.tobytes()
n = len(pos) // 3
gltf = {
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": len(pb) + len(ib)}],
    "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": len(pb)},
        {"buffer": 0, "byteOffset": len(pb), "byteLength": len(ib)},
    ],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": [-1.2] * 3, "max": [1.2] * 3},
        {"bufferView": 1, "componentType": 5125, "count": len(idx), "type": "SCALAR"},
    ],
}
js = json.dumps(gltf).encode()
js += b" " * (-len(js) % 4)
body = pb + ib
with open(out, "wb") as f:
    f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(body)))
    f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
    f.write(struct.pack("<II", len(body), 0x004E4942) + body)
print(f"{out}: {len(idx) // 3} triangles")
