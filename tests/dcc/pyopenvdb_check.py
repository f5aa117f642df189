#!/usr/bin/env python3
"""Reads vslsph's VDB caches with a reader that is not ours: Python pyopenvdb
(Debian's python3-openvdb, OpenVDB 10).

Runs `vslsph simulate` and `vslsph surface` on a small 3D scene into a
temporary folder, twice for the surface (the scene's voxel size, and an
explicit --voxel on a copy of frame 1) and once more on frame 1 for each
storage option and method in VARIANTS (surface.half_float, surface.compression,
surface.method), then
checks every surface VDB:

  * the file holds exactly the grids "surface" (FloatGrid) and "vel" (Vec3SGrid)
  * "surface" is of class level set, with a uniform voxel size equal to the one
    the scene (surface.voxel_size, default 0.5 particle_radius) or --voxel asked
    for, background = half_width * voxel, every active value within
    +-background, negative deep inside the fluid and +background far outside;
    its metadata frame and time_s match the file's frame
  * "vel" has surface.velocity_voxels (default 2) times its voxel size,
    finite values and some motion

and every particle VDB Points file (particles/particles_NNNN.vdb). pyopenvdb
10 has no binding for VDB Points grids (it raises "Tree_ptdataidx32_5_4_3 is
not a supported OpenVDB grid type"), so for those files the grid list, the
grid metadata and the attribute descriptor (names and value types of P, v,
pscale, h, density, neighbors, id) are read with the small reader of the VDB
file layout below, written from OpenVDB's io/Archive, io/GridDescriptor,
MetaMap and points/AttributeSet serialisation, not from vslsph's writer. If
a later pyopenvdb can read the points grid, its attribute list is used too.

Exit codes: 0 pass, 1 fail, 77 skipped (pyopenvdb not importable).
Usage: pyopenvdb_check.py --vslsph BIN --scene SCENE.json [--work DIR] [--keep]
"""

import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

SKIP = 77

try:
    import numpy
    import pyopenvdb as vdb
except ImportError as e:  # depends on the machine
    print(f"SKIP: pyopenvdb (with numpy) is not importable by {sys.executable} ({e}); install Debian's "
          "python3-openvdb and python3-numpy (sudo apt-get install python3-openvdb python3-numpy) and run "
          "the test with /usr/bin/python3")
    sys.exit(SKIP)

FAILURES = []


def check(cond, what):
    print(("  ok    " if cond else "  FAIL  ") + what)
    if not cond:
        FAILURES.append(what)
    return cond


def run(cmd):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        print(p.stdout)
        print(f"FAIL: exit code {p.returncode}")
        sys.exit(1)


# ----------------------------------------------------------------------------
# A minimal reader of the VDB file layout (header, file metadata, grid
# descriptors, grid metadata) and of the VDB Points attribute descriptor.


class Reader:
    def __init__(self, data, pos=0):
        self.d, self.p = data, pos

    def take(self, n):
        if n < 0 or self.p + n > len(self.d):
            raise ValueError(f"read of {n} bytes at {self.p} past the end ({len(self.d)})")
        b = self.d[self.p:self.p + n]
        self.p += n
        return b

    def u32(self):
        return struct.unpack("<I", self.take(4))[0]

    def i32(self):
        return struct.unpack("<i", self.take(4))[0]

    def u64(self):
        return struct.unpack("<Q", self.take(8))[0]

    def i64(self):
        return struct.unpack("<q", self.take(8))[0]

    def string(self, limit=1 << 16):
        n = self.u32()
        if n > limit:
            raise ValueError(f"string of {n} bytes at {self.p - 4}")
        return self.take(n).decode("latin-1")


def read_meta_map(r):
    """MetaMap::readMeta: count, then (name, type name, byte size, value)."""
    meta = {}
    for _ in range(r.i32()):
        name, type_name = r.string(), r.string()
        raw = r.take(r.u32())
        if type_name == "double":
            value = struct.unpack("<d", raw)[0]
        elif type_name == "float":
            value = struct.unpack("<f", raw)[0]
        elif type_name == "int32":
            value = struct.unpack("<i", raw)[0]
        elif type_name == "int64":
            value = struct.unpack("<q", raw)[0]
        elif type_name == "string":
            value = raw.decode("latin-1")
        else:
            value = raw
        meta[name] = value
    return meta


def read_vdb_layout(path):
    """Returns (file version, file metadata, [(grid name, grid type, grid metadata, (start, end))])."""
    with open(path, "rb") as f:
        data = f.read()
    r = Reader(data)
    if r.i64() != 0x56444220:
        raise ValueError(f"{path}: not a VDB file (bad magic number)")
    version = r.u32()
    r.u32(), r.u32()  # library major, minor
    has_offsets = r.take(1) != b"\0"
    if version < 222 or not has_offsets:
        raise ValueError(f"{path}: file version {version} (offsets {has_offsets}) is older than this reader")
    r.take(36)  # UUID, ASCII
    file_meta = read_meta_map(r)
    grids = []
    for _ in range(r.i32()):
        unique = r.string()
        grid_type = r.string()
        r.string()  # instance parent
        grid_pos, block_pos, end_pos = r.i64(), r.i64(), r.i64()
        name = unique.split("\x1e")[0]  # GridDescriptor's suffix for duplicate names
        g = Reader(data, grid_pos)
        g.u32()  # compression flags (file version >= 222)
        grid_meta = read_meta_map(g)
        grids.append((name, grid_type, grid_meta, (grid_pos, end_pos)))
        r.p = end_pos
    return version, file_meta, grids, data


def find_attribute_descriptor(data, start, end):
    """The first VDB Points AttributeSet::Descriptor in data[start:end]:
    uint64 count n, n x (value type, codec) strings, n x (name, uint64 index).
    Returns {name: (value type, codec)} or None. The structural parse is strict
    (every string short and printable, the indices a permutation of 0..n-1),
    so attribute data cannot pass for a descriptor."""

    def printable(s):
        return 0 < len(s) <= 64 and all(32 < ord(c) < 127 for c in s)

    for i in range(start, end - 8):
        n = struct.unpack_from("<Q", data, i)[0]
        if not 1 <= n <= 256:
            continue
        try:
            r = Reader(data, i + 8)
            types = []
            for _ in range(n):
                t, c = r.string(64), r.string(64)
                if not (printable(t) and printable(c)):
                    raise ValueError
                types.append((t, c))
            names = {}
            for _ in range(n):
                name, index = r.string(64), r.u64()
                if not printable(name) or index >= n:
                    raise ValueError
                names[name] = index
            if sorted(names.values()) != list(range(n)):
                raise ValueError
            return {name: types[index] for name, index in names.items()}
        except (ValueError, struct.error):
            continue
    return None


# ----------------------------------------------------------------------------


def check_surface_file(path, frame, fps, voxel, half_width, domain_min, domain_max, inside, outside,
                       expect_half=True, velocity_voxels=2):
    print(f"{path} (frame {frame}, expected voxel {voxel:g} m, half width {half_width:g} voxels)")
    names = [g.name for g in vdb.readAllGridMetadata(path)]
    check(sorted(names) == ["surface", "vel"], f"grids {names} are exactly 'surface' and 'vel'")
    surface = vdb.read(path, "surface")
    check(isinstance(surface, vdb.FloatGrid), f"'surface' is a FloatGrid ({type(surface).__name__})")
    check(surface.gridClass == vdb.GridClass.LEVEL_SET, f"'surface' grid class is level set ({surface.gridClass})")
    vs = surface.transform.voxelSize()
    check(all(math.isclose(v, voxel, rel_tol=1e-6) for v in vs), f"voxel size {tuple(vs)} == {voxel:g} m")
    check(surface.transform.isLinear and surface.transform.typeName == "UniformScaleMap",
          f"transform is a uniform scale ({surface.transform.typeName}), no rotation: Y up as in the scene")
    # surface.half_float (the default) stores the values, the background too, as IEEE half: a relative
    # rounding of at most 2^-11. OpenVDB records it in the grid metadata is_saved_as_half_float.
    half = bool(surface.metadata.get("is_saved_as_half_float", False))
    check(half == expect_half, f"is_saved_as_half_float {half} as the scene asked ({expect_half})")
    rel = 2.0 ** -11 if half else 1e-5
    bg = surface.background
    expected_bg = half_width * voxel
    check(math.isclose(bg, expected_bg, rel_tol=rel), f"background {bg:.6g} == half width * voxel = {expected_bg:.6g} m")
    lo, hi = surface.evalMinMax()
    tol = 1e-6 * expected_bg
    check(-bg - tol <= lo and hi <= bg + tol, f"active values [{lo:.6g}, {hi:.6g}] within +-background {bg:.6g}")
    check(lo < 0 < hi, "the band holds values on both sides of the zero level (a surface exists)")
    check(surface.activeVoxelCount() > 1000, f"{surface.activeVoxelCount()} active voxels")

    # World bounds of the band: inside the domain grown by the band (the level set is in metres, Y up).
    (i0, j0, k0), (i1, j1, k1) = surface.evalActiveVoxelBoundingBox()
    wmin = surface.transform.indexToWorld((i0, j0, k0))
    wmax = surface.transform.indexToWorld((i1, j1, k1))
    margin = expected_bg + 2 * voxel
    check(all(domain_min[a] - margin <= wmin[a] and wmax[a] <= domain_max[a] + margin for a in range(3)),
          f"band bounds {tuple(round(x, 3) for x in wmin)}-{tuple(round(x, 3) for x in wmax)} m lie in the domain")

    acc = surface.getConstAccessor()

    def sample(p):
        ijk = surface.transform.worldToIndexCellCentered(p)
        return acc.getValue(ijk)

    check(math.isclose(sample(inside), -bg, rel_tol=1e-5),
          f"deep inside the fluid {inside}: {sample(inside):.6g} == -background")
    check(math.isclose(sample(outside), bg, rel_tol=1e-5),
          f"far outside the fluid {outside}: {sample(outside):.6g} == +background")

    meta = surface.metadata
    check(meta.get("frame") == frame, f"metadata frame {meta.get('frame')} == {frame}")
    check(math.isclose(meta.get("time_s", -1), frame / fps, rel_tol=1e-9),
          f"metadata time_s {meta.get('time_s')} == {frame}/{fps} s")

    vel = vdb.read(path, "vel")
    check(isinstance(vel, vdb.Vec3SGrid), f"'vel' is a Vec3SGrid ({type(vel).__name__})")
    check(all(math.isclose(v, velocity_voxels * voxel, rel_tol=1e-6) for v in vel.transform.voxelSize()),
          f"'vel' has {velocity_voxels} x the voxel size ({vel.transform.voxelSize()[0]:g} m)")
    check(vel.activeVoxelCount() > 0, f"'vel' has {vel.activeVoxelCount()} active voxels")
    # Grid.evalMinMax orders vectors as a whole, not per component: copy the active box to numpy.
    (i0, j0, k0), (i1, j1, k1) = vel.evalActiveVoxelBoundingBox()
    dense = numpy.zeros((i1 - i0 + 1, j1 - j0 + 1, k1 - k0 + 1, 3), numpy.float32)
    vel.copyToArray(dense, ijk=(i0, j0, k0))
    vmin, vmax = dense.reshape(-1, 3).min(axis=0), dense.reshape(-1, 3).max(axis=0)
    speed = float(numpy.linalg.norm(dense, axis=3).max())
    check(bool(numpy.isfinite(dense).all()) and speed < 100, f"'vel' finite, max speed {speed:.3g} < 100 m/s")
    check(vmin[1] < -0.01, f"fluid falls under gravity: min vel.y {vmin[1]:.3g} < -0.01 m/s (max {vmax[1]:.3g})")


# Scene "surface" options the surface stage is also run with (frame 1), besides the scene's own.
VARIANTS = [{"half_float": False, "compression": "zip"}, {"half_float": True, "compression": "none"},
            {"half_float": False, "compression": "blosc"}, {"method": "density"}]

EXPECTED_ATTRIBUTES = {"P": "vec3s", "v": "vec3s", "pscale": "float", "h": "float", "density": "float",
                       "neighbors": "int32", "id": "int32"}


def check_points_file(path, frame, fps):
    print(f"{path} (frame {frame})")
    try:
        grids, _ = vdb.readAll(path)
        readable = True
        print(f"  note  pyopenvdb {'.'.join(map(str, vdb.LIBRARY_VERSION))} read the points file: {[g.name for g in grids]}")
    except TypeError as e:
        readable = False
        print(f"  note  pyopenvdb {'.'.join(map(str, vdb.LIBRARY_VERSION))} cannot read VDB Points grids "
              f"({e}); reading the grid list and attribute descriptor from the file layout instead")
    if readable:
        if not check([g.name for g in grids] == ["points"], "pyopenvdb: the file holds one grid 'points'"):
            grids = grids[:1]
        g = grids[0] if grids else None
        attrs = None
        for attr in ("attributes", "attributeNames", "getAttributeNames"):
            if g is not None and hasattr(g, attr):
                attrs = getattr(g, attr)
                attrs = attrs() if callable(attrs) else attrs
        if attrs is not None:
            check(set(EXPECTED_ATTRIBUTES) <= set(attrs), f"pyopenvdb attributes {sorted(attrs)}")

    version, file_meta, layout, data = read_vdb_layout(path)
    names = [(n, t) for n, t, _, _ in layout]
    check(len(layout) == 1 and layout[0][0] == "points", f"grid list {names} is one grid 'points'")
    if not layout:
        return
    name, grid_type, meta, (start, end) = layout[0]
    check(grid_type.startswith("Tree_ptdataidx32"), f"grid type {grid_type} is a VDB Points (PointDataGrid) tree")
    check(meta.get("dimension") == 3, f"metadata dimension {meta.get('dimension')} == 3")
    check(isinstance(meta.get("time"), float) and math.isclose(meta["time"], frame / fps, rel_tol=1e-9),
          f"metadata time {meta.get('time')} == {frame}/{fps} s")
    check(meta.get("file_voxel_count", 0) > 0, f"metadata file_voxel_count {meta.get('file_voxel_count')} > 0")
    desc = find_attribute_descriptor(data, start, end)
    check(desc is not None, "the points grid has an attribute descriptor")
    if desc is None:
        return
    print(f"  note  attributes: {', '.join(f'{k} ({v[0]}, {v[1]})' for k, v in sorted(desc.items()))}")
    for attr, value_type in EXPECTED_ATTRIBUTES.items():
        check(attr in desc and desc[attr][0] == value_type,
              f"attribute {attr} of type {value_type} ({desc.get(attr, ('missing',))[0]})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vslsph", required=True, help="the vslsph binary")
    ap.add_argument("--scene", required=True, help="a 3D scene (a tiny one: frames 1-3 are simulated)")
    ap.add_argument("--work", help="work folder (default: a new temporary folder, removed on success)")
    ap.add_argument("--keep", action="store_true", help="keep the work folder")
    ap.add_argument("--voxel", type=float, default=0.015, help="the explicit --voxel of the second surface run")
    args = ap.parse_args()
    print(f"pyopenvdb {'.'.join(map(str, vdb.LIBRARY_VERSION))} from {vdb.__file__}")

    with open(args.scene) as f:
        scene = json.load(f)
    if scene.get("dimension") != 3:
        print(f"FAIL: {args.scene}: the surface stage needs a 3D scene")
        return 1
    r = scene["particle_radius"]
    fps = scene.get("time", {}).get("fps", 25)
    surf = scene.get("surface", {})
    scene_voxel = surf.get("voxel_size", 0.5 * r)  # docs/scene-format.md: default 0.5 particle_radius
    half_width = surf.get("half_width", 3.0)
    dmin, dmax = scene["domain"]["min"], scene["domain"]["max"]
    # Probe points: the centre of the first fluid block (deep inside at frame 1, within 0.12 s of
    # release at frame 3 it has not moved by more than 0.1 m) and the domain's top far corner.
    block = scene["fluid"][0]["box"]
    inside = tuple(0.5 * (a + b) for a, b in zip(block["min"], block["max"]))
    outside = (dmax[0] - 2 * r, dmax[1] - 2 * r, dmax[2] - 2 * r)

    work = args.work or tempfile.mkdtemp(prefix="vslsph_dcc_pyopenvdb_")
    a = os.path.join(work, "scene_voxel")
    b = os.path.join(work, "cli_voxel")
    shutil.rmtree(a, ignore_errors=True)
    shutil.rmtree(b, ignore_errors=True)
    frames = 3
    run([args.vslsph, "simulate", args.scene, "--out", a, "--frames", f"1-{frames}", "--threads", "2"])
    run([args.vslsph, "surface", args.scene, "--out", a, "--frames", f"1-{frames}", "--threads", "2"])
    os.makedirs(os.path.join(b, "particles"))
    shutil.copy(os.path.join(a, "particles", "particles_0001.vdb"), os.path.join(b, "particles"))
    run([args.vslsph, "surface", args.scene, "--out", b, "--frames", "1-1", "--voxel", str(args.voxel),
         "--threads", "2"])

    # Frame 1 again from scene copies with the other storage options (surface.half_float, surface.compression).
    variants = {}
    for k, extra in enumerate(VARIANTS):
        d = os.path.join(work, f"variant_{k}")
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(os.path.join(d, "particles"))
        shutil.copy(os.path.join(a, "particles", "particles_0001.vdb"), os.path.join(d, "particles"))
        copy = dict(scene, surface={**surf, **extra})
        path = os.path.join(d, "scene.json")
        with open(path, "w") as f:
            json.dump(copy, f)
        run([args.vslsph, "surface", path, "--out", d, "--frames", "1-1", "--threads", "2"])
        variants[d] = {**surf, **extra}

    expect_half = surf.get("half_float", True)
    vel_voxels = surf.get("velocity_voxels", 2)  # docs/scene-format.md: "vel" at twice the voxel by default
    for k in range(1, frames + 1):
        check_surface_file(os.path.join(a, "surface", f"surface_{k:04d}.vdb"), k, fps, scene_voxel, half_width,
                           dmin, dmax, inside, outside, expect_half, vel_voxels)
    check_surface_file(os.path.join(b, "surface", "surface_0001.vdb"), 1, fps, args.voxel, half_width, dmin,
                       dmax, inside, outside, expect_half, vel_voxels)
    for d, options in variants.items():
        print(f"  note  surface options {json.dumps(options)}")
        check_surface_file(os.path.join(d, "surface", "surface_0001.vdb"), 1, fps, scene_voxel, half_width, dmin,
                           dmax, inside, outside, options.get("half_float", True),
                           options.get("velocity_voxels", vel_voxels))
    for k in (1, frames):
        check_points_file(os.path.join(a, "particles", f"particles_{k:04d}.vdb"), k, fps)

    if FAILURES:
        print(f"FAILED: {len(FAILURES)} checks (work folder kept: {work})")
        return 1
    print("PASSED: all checks")
    if not args.keep and not args.work:
        shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
