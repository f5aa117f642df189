# Runs inside Blender (3.4, Debian 12): blender -b --factory-startup --python-exit-code 1 \
#   --python tests/dcc/blender_volume.py -- --out OUT_DIR --scene SCENE.json --frames N --still K \
#   --voxel SIZE --png IMAGE.png (tests/dcc/blender_check.py runs it)
#
# Imports OUT_DIR/surface/surface_0001.vdb .. surface_NNNN.vdb as one Volume object with File >
# Import > OpenVDB's operator (sequence detection on), checks the sequence (frame count, the grids
# "surface" (float) and "vel" (vector) loading at the first, middle and last frame, the voxel size, the bounds after the
# Y-up -> Z-up rotation), imports a particle PLY (simulate --ply --z-up) and a mesh PLY (surface
# --mesh) with Blender's PLY importer, meshes the level set with a Volume to Mesh modifier, renders frame K of the volume with Cycles to IMAGE.png
# and checks that the fluid covers part of the image. Prints "VSLSPH-BLENDER: PASS" at the end;
# any failed check raises, and --python-exit-code 1 makes Blender exit with 1.
import argparse
import json
import math
import os
import sys

import bpy
from mathutils import Vector

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser(prog="blender_volume.py")
ap.add_argument("--out", required=True, help="vslsph output folder (surface/, mesh/, particles/)")
ap.add_argument("--frames", type=int, required=True, help="surface frames 1..N to import")
ap.add_argument("--still", type=int, required=True, help="frame to render")
ap.add_argument("--png", required=True, help="rendered image")
ap.add_argument("--voxel", type=float, required=True, help="expected voxel size, m")
ap.add_argument("--scene", required=True, help="the scene file (domain and first fluid block for the bounds checks)")
ap.add_argument("--samples", type=int, default=24)
ap.add_argument("--width", type=int, default=640)
ap.add_argument("--height", type=int, default=360)
args = ap.parse_args(argv)

failures = []
with open(args.scene) as f:
    scene_json = json.load(f)
dmin, dmax = scene_json["domain"]["min"], scene_json["domain"]["max"]
bmin, bmax = scene_json["fluid"][0]["box"]["min"], scene_json["fluid"][0]["box"]["max"]


def z_up(p):
    """vslsph's Y-up point (x, y, z) in Blender's Z-up axes: (x, -z, y)."""
    return (p[0], -p[2], p[1])



def check(cond, what):
    print(("  ok    " if cond else "  FAIL  ") + what, flush=True)
    if not cond:
        failures.append(what)
    return cond


# An empty scene (no default cube, camera, light).
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

# --- the VDB sequence, as File > Import > OpenVDB does it ---------------------------------------
surface_dir = os.path.join(os.path.abspath(args.out), "surface")
names = [f"surface_{k:04d}.vdb" for k in range(1, args.frames + 1)]
for n in names:
    if not os.path.exists(os.path.join(surface_dir, n)):
        raise SystemExit(f"missing {os.path.join(surface_dir, n)}")
result = bpy.ops.object.volume_import(filepath=os.path.join(surface_dir, names[0]), directory=surface_dir,
                                      files=[{"name": n} for n in names], use_sequence_detection=True,
                                      align="WORLD", location=(0, 0, 0))
check(result == {"FINISHED"}, f"volume_import returned {result}")
obj = bpy.context.active_object
check(obj is not None and obj.type == "VOLUME", f"a Volume object was created ({obj and obj.type})")
vol = obj.data
print(f"volume {obj.name}: filepath {vol.filepath}, sequence {vol.is_sequence}, start {vol.frame_start}, "
      f"duration {vol.frame_duration}, offset {vol.frame_offset}")
check(vol.is_sequence, "Blender detected an image sequence")
check(vol.frame_duration == args.frames, f"sequence frame count {vol.frame_duration} == {args.frames}")
check(vol.frame_start == 1, f"sequence starts at frame {vol.frame_start} == 1")

# Y up (vslsph) -> Z up (Blender): +90 degrees about X, (x, y, z) -> (x, -z, y).
obj.rotation_euler = (math.radians(90), 0, 0)
scene.frame_start, scene.frame_end = 1, args.frames

for k in (1, args.frames // 2, args.frames):
    scene.frame_set(k)
    grids = vol.grids
    grids.load()
    gnames = {g.name: g for g in grids}
    check(grids.is_loaded and not grids.error_message,
          f"frame {k}: {os.path.basename(grids.frame_filepath)} loaded ({grids.error_message or 'no error'})")
    check(os.path.basename(grids.frame_filepath) == f"surface_{k:04d}.vdb", f"frame {k} maps to surface_{k:04d}.vdb")
    check(set(gnames) == {"surface", "vel"}, f"frame {k}: grids {sorted(gnames)} are 'surface' and 'vel'")
    if "surface" in gnames:
        g = gnames["surface"]
        check(g.data_type == "FLOAT" and g.channels == 1, f"'surface' is a float grid ({g.data_type}, {g.channels})")
        scale = [Vector(col[:3]).length for col in zip(*[row for row in g.matrix_object])][:3]
        check(all(math.isclose(s, args.voxel, rel_tol=1e-5) for s in scale),
              f"'surface' voxel size {[round(s, 6) for s in scale]} == {args.voxel} m")
    if "vel" in gnames:
        g = gnames["vel"]
        check(g.data_type == "VECTOR_FLOAT" and g.channels == 3, f"'vel' is a vector grid ({g.data_type}, {g.channels})")

# Bounds at frame 1: the first fluid block, rotated to Z up, up to the narrow band.
scene.frame_set(1)
dg = bpy.context.evaluated_depsgraph_get()
ev = obj.evaluated_get(dg)
corners = [ev.matrix_world @ Vector(c) for c in ev.bound_box]
lo = [min(c[a] for c in corners) for a in range(3)]
hi = [max(c[a] for c in corners) for a in range(3)]
print(f"frame 1 world bounds {[round(x, 3) for x in lo]} - {[round(x, 3) for x in hi]}")
# Blender's volume bounds are whole leaf nodes (8^3 voxels) around the narrow band.
band = 9 * args.voxel + 1e-6
blo = [min(a, b) for a, b in zip(z_up(bmin), z_up(bmax))]
bhi = [max(a, b) for a, b in zip(z_up(bmin), z_up(bmax))]
check(all(abs(a - b) <= band for a, b in zip(lo, blo)) and all(abs(a - b) <= band for a, b in zip(hi, bhi)),
      f"frame 1 bounds are the fluid block {[round(x, 3) for x in blo]} - {[round(x, 3) for x in bhi]}, "
      "Z up, metres")

# Velocity grid for motion blur (m/s).
vol.grids.load()
vol.velocity_grid = "vel"
vol.velocity_unit = "SECOND"
check(vol.velocity_grid == "vel", f"velocity grid for motion blur: {vol.velocity_grid!r}")

# --- the PLY files -------------------------------------------------------------------------------
ply_particles = os.path.join(os.path.abspath(args.out), "particles", "particles_0001.ply")
if os.path.exists(ply_particles):
    bpy.ops.import_mesh.ply(filepath=ply_particles)
    pts = bpy.context.active_object
    zs = [v.co.z for v in pts.data.vertices]
    ys = [v.co.y for v in pts.data.vertices]
    check(len(pts.data.vertices) > 0 and len(pts.data.polygons) == 0,
          f"particles PLY: {len(pts.data.vertices)} points, no faces")
    r = scene_json["particle_radius"]
    check(blo[2] - r <= min(zs) and max(zs) <= bhi[2] + r and blo[1] - r <= min(ys) and max(ys) <= bhi[1] + r,
          f"particles PLY (--z-up) is Z up, in the fluid block: z {min(zs):.3f}..{max(zs):.3f}, "
          f"y {min(ys):.3f}..{max(ys):.3f}")
    bpy.data.objects.remove(pts)
ply_mesh = os.path.join(os.path.abspath(args.out), "mesh", "mesh_0001.ply")
if os.path.exists(ply_mesh):
    bpy.ops.import_mesh.ply(filepath=ply_mesh)
    m = bpy.context.active_object
    m.rotation_euler = (math.radians(90), 0, 0)
    check(len(m.data.polygons) > 100, f"mesh PLY: {len(m.data.vertices)} vertices, {len(m.data.polygons)} faces")
    bpy.data.objects.remove(m)

# --- a mesh from the level set: Volume to Mesh modifier, Threshold 0 (its default 0.1 lies outside
# the +-3 voxel band: an empty mesh) --------------------------------------------------------------
bpy.ops.mesh.primitive_cube_add()
holder = bpy.context.active_object
mod = holder.modifiers.new("vdb_mesh", "VOLUME_TO_MESH")
print(f"Volume to Mesh default threshold {mod.threshold:g}")
mod.object, mod.grid_name, mod.threshold = obj, "surface", 0.0
for k in (1, args.frames):
    scene.frame_set(k)
    ev = holder.evaluated_get(bpy.context.evaluated_depsgraph_get())
    me = ev.to_mesh()
    ws = [ev.matrix_world @ v.co for v in me.vertices]
    faces = len(me.polygons)
    ev.to_mesh_clear()
    ys, zs = [w.y for w in ws] or [0], [w.z for w in ws] or [0]
    # Z up: the domain's depth is -y, its height is z; 5 voxels for the spheres and particles a
    # little inside the walls.
    tol = 5 * args.voxel
    check(faces > 100 and -dmax[2] - tol < min(ys) and max(ys) < -dmin[2] + tol and dmin[1] - tol < min(zs) and
          max(zs) < dmax[1] + tol,
          f"Volume to Mesh at frame {k}: {faces} faces, y {min(ys):.3f}..{max(ys):.3f}, "
          f"z {min(zs):.3f}..{max(zs):.3f} m")
bpy.data.objects.remove(holder)

# --- look: water-like volume shader on the level set (inside where surface < 0) ------------------
mat = bpy.data.materials.new("vslsph_water")
mat.use_nodes = True
nt = mat.node_tree
nt.nodes.clear()
out = nt.nodes.new("ShaderNodeOutputMaterial")
attr = nt.nodes.new("ShaderNodeAttribute")
attr.attribute_name = "surface"
# density = 400 * clamp(-surface / voxel, 0, 1): a sharp but antialiased interface.
div = nt.nodes.new("ShaderNodeMath")
div.operation = "MULTIPLY"
div.inputs[1].default_value = -1.0 / args.voxel
div.use_clamp = True
scale = nt.nodes.new("ShaderNodeMath")
scale.operation = "MULTIPLY"
scale.inputs[1].default_value = 400.0
pv = nt.nodes.new("ShaderNodeVolumePrincipled")
pv.inputs["Color"].default_value = (0.55, 0.8, 1.0, 1.0)
pv.inputs["Absorption Color"].default_value = (0.05, 0.35, 0.7, 1.0)
pv.inputs["Anisotropy"].default_value = 0.3
nt.links.new(attr.outputs["Fac"], div.inputs[0])
nt.links.new(div.outputs[0], scale.inputs[0])
nt.links.new(scale.outputs[0], pv.inputs["Density"])
nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])
vol.materials.append(mat)

# Floor under the domain and a sun.
size = [b - a for a, b in zip(dmin, dmax)]
centre = z_up([0.5 * (a + b) for a, b in zip(dmin, dmax)])
bpy.ops.mesh.primitive_plane_add(size=1, location=(centre[0], centre[1], dmin[1]))
floor = bpy.context.active_object
floor.scale = (2 * size[0], 4 * size[2], 1)
fmat = bpy.data.materials.new("floor")
fmat.use_nodes = True
bsdf = fmat.node_tree.nodes["Principled BSDF"]
bsdf.inputs["Base Color"].default_value = (0.55, 0.55, 0.55, 1)
bsdf.inputs["Roughness"].default_value = 0.8
floor.data.materials.append(fmat)

sun_data = bpy.data.lights.new("sun", type="SUN")
sun_data.energy = 3.0
sun_data.angle = math.radians(3)
sun = bpy.data.objects.new("sun", sun_data)
sun.rotation_euler = (math.radians(40), math.radians(-25), math.radians(30))
scene.collection.objects.link(sun)

world = bpy.data.worlds.new("world")
world.use_nodes = True
# Neutral grey sky and floor: the only coloured pixels of the image are the water's.
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.40, 0.40, 0.40, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.8
scene.world = world

cam_data = bpy.data.cameras.new("camera")
cam_data.lens = 35
cam = bpy.data.objects.new("camera", cam_data)
scene.collection.objects.link(cam)
# The shot of dam_break_3d_tiny (1.2 x 0.8 x 0.4 m), scaled with the domain's length.
target = Vector((centre[0], centre[1], dmin[1] + 0.06 * size[1]))
cam.location = target + Vector((0.45, -1.55, 0.8)) * (size[0] / 1.2)
cam.rotation_euler = (target - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.camera = cam

scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = args.samples
scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
scene.cycles.seed = 1
scene.cycles.max_bounces = 4
scene.cycles.volume_bounces = 1
scene.cycles.volume_step_rate = 1.0
scene.render.resolution_x, scene.render.resolution_y = args.width, args.height
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = 2
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGB"
scene.render.image_settings.compression = 100
scene.view_settings.view_transform = "Filmic"
scene.frame_set(args.still)
scene.render.filepath = os.path.abspath(args.png)
bpy.ops.render.render(write_still=True)
check(os.path.exists(args.png), f"rendered {args.png}")

# The fluid must show: sky, floor and sun are neutral grey, so the bluish pixels (b - r > 0.08)
# are the water's.
img = bpy.data.images.load(os.path.abspath(args.png))
px = list(img.pixels)
n = img.size[0] * img.size[1]
blue = sum(1 for i in range(n) if px[4 * i + 2] - px[4 * i] > 0.08)
bg_row = [px[4 * (i + (img.size[1] - 1) * img.size[0]): 4 * (i + (img.size[1] - 1) * img.size[0]) + 3]
          for i in (0, img.size[0] - 1)]
print(f"image {img.size[0]}x{img.size[1]}: {100 * blue / n:.1f} % water-coloured pixels; top corners {bg_row}")
check(img.size[0] == args.width and img.size[1] == args.height, f"image size {tuple(img.size)}")
check(0.03 < blue / n < 0.8, f"the fluid covers {100 * blue / n:.1f} % of the image (3-80 %)")

if failures:
    raise SystemExit(f"VSLSPH-BLENDER: FAIL ({len(failures)} checks): " + "; ".join(failures))
print("VSLSPH-BLENDER: PASS")
