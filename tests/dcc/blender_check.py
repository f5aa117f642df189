#!/usr/bin/env python3
"""Headless Blender round trip of vslsph's caches (CTest label dcc, not in the fast set).

Runs `vslsph simulate --ply --z-up` and `vslsph surface --mesh` on a small 3D scene into a
temporary folder, then `blender -b --python tests/dcc/blender_volume.py`, which imports the
surface VDB sequence as a Volume object, checks it (frame count, grids "surface" and "vel" at
several frames, voxel size, Z-up bounds), imports a particle PLY and a mesh PLY, and renders one
still with Cycles. The image is checked (size, the fluid visible, under 300 KB) and copied to
--png (the CTest writes docs/img/blender_volume.png, the picture of docs/dcc.md).

Exit codes: 0 pass, 1 fail, 77 skipped (blender not installed).
Usage: blender_check.py --vslsph BIN --scene SCENE.json [--png OUT.png] [--work DIR] [--keep]
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, timeout=None):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    return p.returncode, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vslsph", required=True)
    ap.add_argument("--scene", required=True, help="a small 3D scene")
    ap.add_argument("--blender", default=os.environ.get("BLENDER", "blender"), help="blender binary (or $BLENDER)")
    ap.add_argument("--frames", type=int, default=8, help="frames 1..N are simulated, surfaced and imported")
    ap.add_argument("--still", type=int, default=7, help="the frame rendered")
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--png", help="copy the rendered still here")
    ap.add_argument("--work", help="work folder (default: a new temporary folder, removed on success)")
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()

    blender = shutil.which(args.blender)
    if not blender:
        print(f"SKIP: blender is not installed ({args.blender!r} not on PATH); "
              "install it with `sudo apt-get install blender` (Debian 12: Blender 3.4) to run the dcc tests")
        return SKIP
    rc, version = run([blender, "--version"], timeout=120)
    print(version.strip().splitlines()[0] if version.strip() else f"blender --version: exit code {rc}")

    with open(args.scene) as f:
        scene = json.load(f)
    voxel = scene.get("surface", {}).get("voxel_size", 0.5 * scene["particle_radius"])

    work = args.work or tempfile.mkdtemp(prefix="vslsph_dcc_blender_")
    out = os.path.join(work, "out")
    shutil.rmtree(out, ignore_errors=True)
    frames = f"1-{args.frames}"
    for cmd in ([args.vslsph, "simulate", args.scene, "--out", out, "--frames", frames, "--ply", "--z-up"],
                [args.vslsph, "surface", args.scene, "--out", out, "--frames", frames, "--mesh"]):
        rc, log = run(cmd)
        if rc != 0:
            print(log)
            print(f"FAIL: exit code {rc}")
            return 1

    png = os.path.join(work, "blender_volume.png")
    rc, log = run([blender, "-b", "--factory-startup", "--python-exit-code", "1",
                   "--python", os.path.join(HERE, "blender_volume.py"), "--",
                   "--out", out, "--frames", str(args.frames), "--still", str(args.still), "--png", png,
                   "--voxel", repr(voxel), "--scene", args.scene, "--samples", str(args.samples)], timeout=1500)
    # Blender's render progress lines ("Fra:1 Mem:...") are many; keep the rest.
    print("\n".join(line for line in log.splitlines() if not line.startswith("Fra:")))
    ok = rc == 0 and "VSLSPH-BLENDER: PASS" in log
    if not ok:
        print(f"FAIL: blender exit code {rc}" + ("" if "VSLSPH-BLENDER: PASS" in log else ", no PASS line"))
    elif not os.path.exists(png):
        print(f"FAIL: {png} was not written")
        ok = False
    else:
        size = os.path.getsize(png)
        print(f"{png}: {size / 1024:.0f} KB")
        if size >= 300 * 1024:
            print("FAIL: the still is over 300 KB (docs/img must stay small)")
            ok = False
        elif args.png:
            os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
            shutil.copyfile(png, args.png)
            print(f"copied to {args.png}")
    if not ok:
        print(f"FAILED (work folder kept: {work})")
        return 1
    print("PASSED")
    if not args.keep and not args.work:
        shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
