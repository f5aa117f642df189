#!/usr/bin/python3
"""Per-frame splash counts from `vslsph simulate --ply` output (docs/solvers.md, "Splash").

usage: scripts/splash_counts.py SCENE.json OUTDIR [--frames A-B] [--inside xmin,ymin,zmin,xmax,ymax,zmax]

Per frame, from OUTDIR/particles/particles_NNNN.ply:
  n        fluid particles
  nb0      particles without a fluid neighbour within h0 = support_factor r
  nb_lt3   particles with fewer than 3
  grp_lt10 particles in connected groups (link h0) of fewer than 10
  front    largest x of a particle with >= 3 neighbours (m)
  top      largest y of a particle with >= 3 neighbours (m)
  KE PE E  kinetic, potential (above y = 0) and total energy, J (mass rho0 (2r)^D)
  spray    points in OUTDIR/spray/spray_NNNN.ply (the surface stage's spray, -1 if not surfaced)
  outside  with --inside: particles outside that box (e.g. thrown out of a tank)
Only numpy (Debian python3-numpy, installed by scripts/setup); call /usr/bin/python3.
"""
import argparse
import glob
import json
import os
import sys

import numpy as np


def read_ply(path):
    """Binary little-endian PLY vertices as a numpy record array (float/int properties only)."""
    data = open(path, 'rb').read()
    end = data.find(b'end_header\n')
    if end < 0:
        sys.exit('%s: no end_header' % path)
    header = data[:end].decode('ascii', 'replace').split('\n')
    if 'format binary_little_endian 1.0' not in header:
        sys.exit('%s: expected binary_little_endian PLY' % path)
    n, fields = None, []
    types = {'float': '<f4', 'double': '<f8', 'int': '<i4', 'uint': '<u4'}
    for line in header:
        w = line.split()
        if w[:2] == ['element', 'vertex']:
            n = int(w[2])
        elif w[:1] == ['property'] and n is not None:
            if w[1] not in types:
                sys.exit('%s: property type %s not read' % (path, w[1]))
            fields.append((w[2], types[w[1]]))
    dt = np.dtype(fields)
    body = end + len(b'end_header\n')
    if len(data) - body < n * dt.itemsize:
        sys.exit('%s: truncated (%d vertices expected)' % (path, n))
    return np.frombuffer(data[body:body + n * dt.itemsize], dtype=dt)


def vertex_count(path):
    with open(path, 'rb') as f:
        for line in f:
            if line.startswith(b'element vertex'):
                return int(line.split()[2])
            if line.startswith(b'end_header'):
                break
    return 0


def pairs_within(x, radius):
    """Index pairs (i < j) closer than radius, by a uniform grid of cell = radius."""
    cell = np.floor(x / radius).astype(np.int64)
    cell -= cell.min(axis=0)
    dims = cell.max(axis=0) + 3
    strides = np.cumprod(np.concatenate(([1], dims[:-1])))
    key = ((cell + 1) * strides).sum(axis=1)
    order = np.argsort(key, kind='stable')
    sorted_key = key[order]
    out_i, out_j = [], []
    d = x.shape[1]
    offsets = np.stack(np.meshgrid(*([[-1, 0, 1]] * d), indexing='ij'), -1).reshape(-1, d)
    for off in offsets:
        nkey = key + (off * strides).sum()
        lo = np.searchsorted(sorted_key, nkey, 'left')
        hi = np.searchsorted(sorted_key, nkey, 'right')
        cnt = hi - lo
        i = np.repeat(np.arange(len(x)), cnt)
        start = np.repeat(lo - np.concatenate(([0], np.cumsum(cnt)[:-1])), cnt)
        j = order[start + np.arange(cnt.sum())]
        keep = i < j
        i, j = i[keep], j[keep]
        close = ((x[i] - x[j]) ** 2).sum(axis=1) < radius * radius
        out_i.append(i[close])
        out_j.append(j[close])
    return np.concatenate(out_i), np.concatenate(out_j)


def component_sizes(n, i, j):
    """Size of each particle's connected component (label propagation with pointer jumping)."""
    label = np.arange(n)
    while True:
        old = label.copy()
        m = np.minimum(label[i], label[j])
        np.minimum.at(label, i, m)
        np.minimum.at(label, j, m)
        label = label[label]
        if np.array_equal(label, old):
            break
    return np.bincount(label, minlength=n)[label]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('scene')
    ap.add_argument('out')
    ap.add_argument('--frames', help='A-B (frames from 1)')
    ap.add_argument('--inside', help='xmin,ymin,zmin,xmax,ymax,zmax: count particles outside this box')
    a = ap.parse_args()
    scene = json.load(open(a.scene))
    r = scene['particle_radius']
    dim = scene['dimension']
    h0 = scene.get('support_factor', 4) * r
    mass = scene.get('rest_density', 1000) * (2 * r) ** dim
    g = -scene.get('gravity', [0, -9.81, 0][:dim])[1]
    lo_f, hi_f = 1, 10 ** 9
    if a.frames:
        try:
            lo_f, hi_f = (int(v) for v in a.frames.split('-'))
        except ValueError:
            sys.exit('--frames: expected A-B, got %r' % a.frames)
    box = None
    if a.inside:
        box = np.array([float(v) for v in a.inside.split(',')])
        if len(box) != 2 * dim:
            sys.exit('--inside: expected %d numbers (min then max corner)' % (2 * dim))
    files = sorted(glob.glob(os.path.join(a.out, 'particles', 'particles_*.ply')))
    if not files:
        sys.exit('%s: no particles/particles_*.ply (simulate with --ply)' % a.out)
    cols = ['frame', 't', 'n', 'nb0', 'nb_lt3', 'grp_lt10', 'front', 'top', 'KE', 'PE', 'E', 'spray']
    if box is not None:
        cols.append('outside')
    print(' '.join(cols))
    fps = scene.get('time', {}).get('fps', 25)
    for path in files:
        k = int(path[-8:-4])
        if k < lo_f or k > hi_f:
            continue
        p = read_ply(path)
        x = np.stack([p['x'], p['y'], p['z']], 1)[:, :dim].astype(float)
        v = np.stack([p['vx'], p['vy'], p['vz']], 1)[:, :dim].astype(float)
        i, j = pairs_within(x, h0 * 0.999)
        nb = np.bincount(i, minlength=len(x)) + np.bincount(j, minlength=len(x))
        body = nb >= 3
        size = component_sizes(len(x), i, j)
        ke = 0.5 * mass * (v ** 2).sum()
        pe = mass * g * x[:, 1].sum()
        spray_path = os.path.join(a.out, 'spray', 'spray_%04d.ply' % k)
        spray = vertex_count(spray_path) if os.path.exists(spray_path) else -1
        row = [k, '%.3f' % (k / fps), len(x), int((nb == 0).sum()), int((nb < 3).sum()), int((size < 10).sum()),
               '%.3f' % (x[body, 0].max() if body.any() else float('nan')),
               '%.3f' % (x[body, 1].max() if body.any() else float('nan')),
               '%.1f' % ke, '%.1f' % pe, '%.1f' % (ke + pe), spray]
        if box is not None:
            out = ((x < box[:dim]) | (x > box[dim:])).any(axis=1)
            row.append(int(out.sum()))
        print(' '.join(str(c) for c in row))
        sys.stdout.flush()


if __name__ == '__main__':
    main()
