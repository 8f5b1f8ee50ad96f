#!/usr/bin/env python3
"""Equal-time peer benchmark: Duality against Mitsuba 3 (llvm_ad_rgb: its `path` integrator, and its
`ptracer`, the particle tracer that is light tracing's like-for-like peer) on the same glTF
scene, the same machine, the same seconds. Run through docs/peer_bench.sh, which
installs what this needs.

The glTF is translated for Mitsuba exactly as shared/scene-semantics.md reads it, for the subset
a Lambertian scene uses (meshes with node transforms, baseColorFactor with metallic 0 and
specular 0, one-sided emission = emissiveFactor × emissive_strength, the perspective camera of
the first camera node, box pixel filter); anything else is refused with a message.

Both renderers' images are compared with one long reference (Mitsuba, two independent halves
whose difference also estimates the reference's own noise, which is subtracted); relMSE is
Duality's metric: mean over pixels and channels of (x − r)² / (r² + 0.01).

Every Mitsuba render draws its chunks' seeds from a range of its own (`SEEDS`): a timed image
that shared chunks with the reference would be correlated with it and its error read too low.
Each renderer's seconds are split into `--slices` slices run in turn (Mitsuba's, then each
Duality integrator's, then again), and each renderer's slices are averaged weighted by their
samples: this machine's throughput drifts by tens of per cent within minutes, and interleaving
gives every renderer the same phases.
"""
import argparse
import base64
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def refuse(path, what):
    sys.exit(f"error: {path}: {what} (the peer benchmark translates Lambertian glTF scenes only)")


def load_gltf(path):
    g = json.load(open(path))
    base = os.path.dirname(path)
    buffers = []
    for b in g["buffers"]:
        uri = b["uri"]
        if uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            buffers.append(open(os.path.join(base, uri), "rb").read())

    def accessor(i):
        a = g["accessors"][i]
        if "sparse" in a:
            refuse(path, "sparse accessor")
        v = g["bufferViews"][a["bufferView"]]
        n, k = a["count"], WIDTH[a["type"]]
        dt = np.dtype(COMPONENT[a["componentType"]])
        stride = v.get("byteStride", dt.itemsize * k)
        start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        raw = np.frombuffer(buffers[v["buffer"]], dtype=np.uint8, count=stride * (n - 1) + dt.itemsize * k, offset=start)
        out = np.lib.stride_tricks.as_strided(raw, shape=(n, k * dt.itemsize), strides=(stride, 1)).copy()
        return out.view(dt).reshape(n, k)

    def local(node):
        if "matrix" in node:
            return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T
        t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
        x, y, z, w = node.get("rotation", [0, 0, 0, 1])
        s = np.array(node.get("scale", [1, 1, 1]), dtype=np.float64)
        r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        m = np.eye(4)
        m[:3, :3] = r * s
        m[:3, 3] = t
        return m

    meshes, camera = [], None
    scene = g["scenes"][g.get("scene", 0)]

    def walk(i, parent):
        nonlocal camera
        node = g["nodes"][i]
        m = parent @ local(node)
        if "camera" in node and camera is None:
            c = g["cameras"][node["camera"]]
            if c["type"] != "perspective" or "aperture_radius" in c.get("extras", {}):
                refuse(path, "a camera other than a perspective pinhole")
            camera = (m, c["perspective"]["yfov"])
        if "mesh" in node:
            for prim in g["meshes"][node["mesh"]]["primitives"]:
                if prim.get("mode", 4) != 4:
                    refuse(path, "a primitive that is not a triangle list")
                p = accessor(prim["attributes"]["POSITION"]).astype(np.float64)
                p = (m[:3, :3] @ p.T).T + m[:3, 3]
                idx = accessor(prim["indices"]).reshape(-1) if "indices" in prim else np.arange(len(p))
                mat = g["materials"][prim["material"]] if "material" in prim else {}
                meshes.append((p.astype(np.float32), idx.astype(np.uint32).reshape(-1, 3), mat))
        for c in node.get("children", []):
            walk(c, m)

    for i in scene["nodes"]:
        walk(i, np.eye(4))
    if camera is None:
        refuse(path, "no camera")
    return meshes, camera


def material_dicts(path, mat):
    pbr = mat.get("pbrMetallicRoughness", {})
    ext = mat.get("extensions", {})
    if pbr.get("metallicFactor", 1.0) != 0.0 or ext.get("KHR_materials_specular", {}).get("specularFactor", 1.0) != 0.0:
        refuse(path, f"material '{mat.get('name')}' is not Lambertian (metallic 0, specularFactor 0)")
    for key in ("baseColorTexture", "metallicRoughnessTexture"):
        if key in pbr:
            refuse(path, "textures")
    if "emissiveTexture" in mat or "KHR_materials_transmission" in ext:
        refuse(path, "emissive textures or transmission")
    rgb = pbr.get("baseColorFactor", [1, 1, 1, 1])[:3]
    bsdf = {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": rgb}}}
    le = np.array(mat.get("emissiveFactor", [0, 0, 0])) * ext.get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0)
    if mat.get("doubleSided") and le.max() > 0:
        refuse(path, "double-sided emitters")
    emitter = {"type": "area", "radiance": {"type": "rgb", "value": le.tolist()}} if le.max() > 0 else None
    return bsdf, emitter


def mitsuba_scene(mi, path, width, height, max_depth):
    meshes, (cam, yfov) = load_gltf(path)
    d = {"type": "scene", "integrator": {"type": "path", "max_depth": max_depth + 1}}  # Mitsuba counts the camera vertex
    origin = cam[:3, 3]
    forward = -cam[:3, 2]
    up = cam[:3, 1]
    d["sensor"] = {
        "type": "perspective",
        "fov": float(np.degrees(yfov)),
        "fov_axis": "y",
        "to_world": mi.ScalarTransform4f().look_at(origin=origin.tolist(), target=(origin + forward).tolist(), up=up.tolist()),
        "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        "sampler": {"type": "independent"},
    }
    tmp = tempfile.mkdtemp(prefix="peer-ply-")
    for k, (p, idx, mat) in enumerate(meshes):
        ply = os.path.join(tmp, f"mesh{k}.ply")
        with open(ply, "wb") as f:
            f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(p)}\nproperty float x\nproperty float y\n"
                     f"property float z\nelement face {len(idx)}\nproperty list uchar uint vertex_indices\nend_header\n").encode())
            f.write(p.astype("<f4").tobytes())
            faces = np.zeros(len(idx), dtype=[("n", "u1"), ("v", "<u4", 3)])
            faces["n"] = 3
            faces["v"] = idx
            f.write(faces.tobytes())
        bsdf, emitter = material_dicts(path, mat)
        # face_normals: flat shading from the winding, as glTF without NORMAL.
        shape = {"type": "ply", "filename": ply, "face_normals": True, "bsdf": bsdf}
        if emitter is not None:
            shape["emitter"] = emitter
        d[f"mesh{k}"] = shape
    return mi.load_dict(d)


def rel_mse(x, r):
    return float(np.mean((x - r) ** 2 / (r * r + 1e-2)))


def two_half_rel_mse(a, b):
    m = 0.5 * (a + b)
    return float(np.mean(0.25 * (a - b) ** 2 / (m * m + 1e-2)))


def read_exr(mi, p):
    return np.array(mi.Bitmap(p).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32))[:, :, :3].astype(np.float64)


# Mitsuba's seed ranges: chunk n of a render started at `seed` uses seed + n (n < SEEDS).
SEEDS = 10**6


def mitsuba_for(mi, scene, seconds, seed, chunk=32, integrator=None):
    """Renders chunks of `chunk` spp (seeds seed, seed + 1, …, fewer than SEEDS) until `seconds`
    are spent, as Duality's --time does; a first chunk (seed − 1, from the range below) compiles
    Mitsuba's kernel and is not counted (nor is it in Duality, whose timer starts after its
    pipelines are built). `integrator`: the scene's (`path`) when None."""
    mi.render(scene, integrator=integrator, spp=chunk, seed=seed - 1)
    acc, n, t0 = None, 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        img = np.array(mi.render(scene, integrator=integrator, spp=chunk, seed=seed + n), dtype=np.float64)[:, :, :3]
        acc = img if acc is None else acc + img
        n += 1
        if n >= SEEDS - 1:
            sys.exit("error: a Mitsuba render ran out of its seed range")
    return acc / n, n * chunk, time.perf_counter() - t0


def host_cpu():
    """The CPU as `duality bench` names it: lavapipe compiles for the host's vector extensions,
    so an AVX-512 host and an AVX2 one are different machines for these figures."""
    try:
        text = open("/proc/cpuinfo").read()
    except OSError:
        return "unknown CPU"
    info = dict(l.split(":", 1) for l in text.splitlines() if ":" in l)
    info = {k.strip(): v.strip() for k, v in info.items()}
    flags = info.get("flags", "").split()
    vector = "AVX-512" if "avx512f" in flags else ("AVX2, no AVX-512" if "avx2" in flags else "no AVX2")
    return f"{info.get('model name', 'unknown CPU')} (family {info.get('cpu family', '?')}, model {info.get('model', '?')}), {vector}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("--duality", required=True)
    ap.add_argument("--seconds", type=float, default=20)
    ap.add_argument("--width", type=int, default=128)
    ap.add_argument("--height", type=int, default=128)
    ap.add_argument("--max-depth", type=int, default=32)
    ap.add_argument("--reference-factor", type=float, default=8, help="reference time = factor × seconds (two halves)")
    ap.add_argument("--integrators", default="pt,bdpt")
    ap.add_argument("--slices", type=int, default=4, help="each renderer's seconds in this many interleaved slices")
    ap.add_argument("--mitsuba-integrators", default="path,ptracer",
                    help="Mitsuba's integrators to time (path first: the reference and the × Mitsuba column use it)")
    a = ap.parse_args()

    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    scene = mitsuba_scene(mi, a.scene, a.width, a.height, a.max_depth)
    px = a.width * a.height
    print(f"machine     {host_cpu()}, {os.cpu_count()} cores")
    print(f"scene       {a.scene}, {a.width}×{a.height}, max depth {a.max_depth}, {a.seconds:g} s each")
    mitsuba_integrators = a.mitsuba_integrators.split(",")
    if mitsuba_integrators[0] != "path":
        sys.exit("error: --mitsuba-integrators must start with path (the reference is rendered with it)")
    print(f"mitsuba     {mi.__version__} ({mi.variant()}; {', '.join(mitsuba_integrators)})")

    half = a.reference_factor * a.seconds / 2
    ref_a, spp_a, _ = mitsuba_for(mi, scene, half, 1 * SEEDS + 1)
    ref_b, spp_b, _ = mitsuba_for(mi, scene, half, 2 * SEEDS + 1)
    ref = 0.5 * (ref_a + ref_b)
    ref_noise = two_half_rel_mse(ref_a, ref_b)
    print(f"reference   Mitsuba, {spp_a + spp_b} spp in two halves; its own relMSE ≈ {ref_noise:.3g} (subtracted below)")
    slices = max(1, a.slices)
    print(f"timing      {slices} interleaved slices of {a.seconds / slices:g} s per renderer")

    # name → [Σ spp · image, Σ spp, Σ seconds] over the slices.
    acc = {}
    def add(name, img, spp, secs):
        s = acc.setdefault(name, [0.0, 0, 0.0])
        s[0] = s[0] + spp * img
        s[1] += spp
        s[2] += secs
    integrators = {name: None if name == "path" else mi.load_dict({"type": name, "max_depth": a.max_depth + 1})
                   for name in mitsuba_integrators}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(slices):
            for j, name in enumerate(mitsuba_integrators):
                seed = (3 + j * slices + k) * SEEDS + 1
                img, spp, secs = mitsuba_for(mi, scene, a.seconds / slices, seed, integrator=integrators[name])
                add(f"mitsuba {name}", img, spp, secs)
            for integ in a.integrators.split(","):
                out = os.path.join(tmp, f"{integ}-{k}.exr")
                cmd = [a.duality, "render", a.scene, "-o", out, "--width", str(a.width), "--height", str(a.height),
                       "--integrator", integ, "--max-depth", str(a.max_depth), "--time", str(a.seconds / slices),
                       "--seed", str(404 + k)]
                res = subprocess.run(cmd, capture_output=True, text=True)
                if res.returncode != 0:
                    sys.exit(f"error: {' '.join(cmd)} failed:\n{res.stderr}")
                m = re.search(r", (\d+) spp, \w+\) in ([\d.]+) s", res.stderr)
                if not m:
                    sys.exit(f"error: cannot read the spp and time from Duality's output:\n{res.stderr}")
                add(f"duality {integ}", read_exr(mi, out), int(m.group(1)), float(m.group(2)))
    rows = [(name, spp, secs, rel_mse(sum_img / spp, ref) - ref_noise) for name, (sum_img, spp, secs) in acc.items()]
    mit = rows[0][3]
    errs = dict((name, err) for name, _, _, err in rows)
    # Like for like: light tracing against Mitsuba's particle tracer, the rest against its path
    # tracer (Mitsuba 3 has no bidirectional integrator).
    peer = {"duality lt": "mitsuba ptracer"}
    print()
    print(f"{'renderer':<16} {'spp':>7} {'seconds':>8} {'paths/s':>10} {'relMSE':>10} {'× Mitsuba':>10} {'× like':>8}")
    for name, spp, secs, err in rows:
        pps = px * spp / secs if spp else float("nan")
        like = errs.get(peer.get(name, "mitsuba path")) if name.startswith("duality") else None
        like = f"{err / like:>8.2f}" if like else f"{'':>8}"
        print(f"{name:<16} {spp if spp else '?':>7} {secs:>8.2f} {pps / 1e3:>9.0f}k {err:>10.3g} {err / mit:>10.2f} {like}")
    print("(relMSE ∝ 1/time for unbiased renderers: the ratios are also time ratios to equal error. × Mitsuba:")
    print(" against its path tracer; × like: light tracing against its particle tracer, the rest against")
    print(" its path tracer)")


if __name__ == "__main__":
    main()
