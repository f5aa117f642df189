#!/usr/bin/python3
"""Wall pressure of a 2D dam break against Buchner's (2002) sensor P1 (issue 17).

usage: scripts/wall_pressure_validation.py [--out DIR] [--vslsph build/apps/vslsph] [--radius R]
                                           [--variants NAME,NAME...] [--threads N] [--rescore]
                                           [--peer LABEL=FILE.json:KEY ...]

Runs scenes/wall_pressure_2d.json (H = 0.6 m column, 3.22 m tank, probe P1 on the right wall 0.16 m above the
floor) under each solver variant, reads DIR/<variant>/probes.csv and compares p / (rho g H) against the
digitised measurement scenes/studies/data/buchner2002_p1_trixiparticles.csv over T = t sqrt(g/H) in [2, 7]:
The simulation's readings are averaged over 0.05 in T (12 ms) around each measured point, each sample
weighted by its step's length (the digitised curve has no faster content), then:
  arrival   first T at which the raw reading exceeds 0.1 rho g H (measured: between 2.47 and 2.49)
  rise max  the largest average over T in [2, 3.3], the first impact (measured: 0.69)
  plateau   the mean average over T in [3.3, 5.0] (measured: 0.54)
  median    the median raw reading over T in [3.3, 5.0] (one sample per step; far below the plateau
            column when the readings are spikes on a near-zero floor)
  peak2     the largest average over T in [5.5, 7], the wave falling back, and its T (measured: 0.88 at 5.83)
  raw max   the largest raw reading over T in [2, 7] (the acoustic spikes a point sensor sees)
  rms       root mean square of average - measured over the measured points with T in [2, 7] that the
            run reached
  within    share of those points where the average is within 0.1 rho g H of the measurement
--rescore scores the probes.csv files already in DIR/<variant>/ without simulating (a run that ended early
is marked by where its probes end). --peer scores another code's sensor series the same way: a JSON file
of TrixiParticles.jl's validation format ({KEY: {"time": [s], "values": [Pa]}}, e.g. its
validation/dam_break_2d/validation_reference_wcsph_80.json with KEY pressure_P4_fluid_1, the sensor 0.164 m
above the floor).
Writes DIR/wall_pressure.md (the table) and DIR/wall_pressure.png (the curves; needs matplotlib).
Only numpy (and matplotlib for the plot); call /usr/bin/python3.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
H, RHO, G = 0.6, 1000.0, 9.81

# name: solver keys merged into the scene's "solver" block.
VARIANTS = {
    'wcsph': {'method': 'wcsph'},
    'wcsph_adami': {'method': 'wcsph', 'boundary_pressure': 'adami'},
    'wcsph_adami_fourtakas': {'method': 'wcsph', 'boundary_pressure': 'adami', 'density': 'continuity',
                              'density_diffusion': {'model': 'fourtakas'}},
    'vslsph': {'method': 'vslsph'},
    'vslsph_adami': {'method': 'vslsph', 'pressure_force': 'symmetric', 'boundary_pressure': 'adami'},
    'vslsph_adami_fourtakas': {'method': 'vslsph', 'pressure_force': 'symmetric', 'boundary_pressure': 'adami',
                               'density': 'continuity', 'density_diffusion': {'model': 'fourtakas'}},
    'dfsph': {'method': 'dfsph'},
}


def read_measured():
    rows = np.loadtxt(os.path.join(ROOT, 'scenes/studies/data/buchner2002_p1_trixiparticles.csv'),
                      delimiter=',', comments='#', skiprows=0, dtype=str)
    rows = rows[1:].astype(float)  # drop the header row
    return rows[:, 0], rows[:, 1]


def read_probe(path):
    with open(path) as f:
        reader = csv.DictReader(f)
        t, p = [], []
        for row in reader:
            t.append(float(row['time']))
            p.append(float(row['P1_p']))
    return np.array(t) * np.sqrt(G / H), np.array(p) / (RHO * G * H)


def time_average(T, P, lo, hi):
    """Mean of P over [lo, hi], each sample weighted by the step it closes (steps vary in length)."""
    dT = np.diff(T, prepend=T[0])
    sel = (T > lo) & (T <= hi)
    return float(np.sum(P[sel] * dT[sel]) / np.sum(dT[sel])) if np.sum(dT[sel]) > 0 else float('nan')


def metrics(T, P, Tm, Pm):
    avg = np.array([time_average(T, P, tm - 0.025, tm + 0.025) for tm in Tm])
    sel = (Tm >= 2) & (Tm <= 7) & np.isfinite(avg)  # a run stopped early has no average at the late points
    diff = (avg - Pm)[sel]
    above = np.nonzero(P > 0.1)[0]

    def avg_max(lo, hi):
        w = (Tm >= lo) & (Tm <= hi) & np.isfinite(avg)
        if not np.any(w):
            return float('nan'), float('nan')
        k = np.nanargmax(np.where(w, avg, -np.inf))
        return float(avg[k]), float(Tm[k])
    plateau = avg[(Tm >= 3.3) & (Tm <= 5.0)]
    raw_plateau = P[(T >= 3.3) & (T <= 5.0)]
    peak2, peak2_T = avg_max(5.5, 7.0)
    raw = P[(T >= 2) & (T <= 7)]
    return {
        'arrival': T[above[0]] if len(above) else float('nan'),
        'first_peak': avg_max(2, 3.3)[0],
        'plateau': float(np.nanmean(plateau)),
        'median': float(np.median(raw_plateau)) if len(raw_plateau) else float('nan'),
        'peak2': peak2,
        'peak2_T': peak2_T,
        'raw_max': float(raw.max()) if len(raw) else float('nan'),
        'rms': float(np.sqrt(np.mean(diff ** 2))) if len(diff) else float('nan'),
        'within': float(np.mean(np.abs(diff) <= 0.1)) if len(diff) else float('nan'),
        'points': int(len(diff)),
    }, avg


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--out', default='out/wall_pressure')
    ap.add_argument('--vslsph', default=os.path.join(ROOT, 'build/apps/vslsph'))
    ap.add_argument('--radius', type=float, default=None, help='particle radius, m (default: the scene\'s)')
    ap.add_argument('--variants', default=','.join(VARIANTS))
    ap.add_argument('--threads', type=int, default=2)
    ap.add_argument('--rescore', action='store_true', help='score the probes.csv files in DIR, simulate nothing')
    ap.add_argument('--peer', action='append', default=[], help='LABEL=FILE.json:KEY, another code\'s sensor series')
    args = ap.parse_args()
    scene = json.load(open(os.path.join(ROOT, 'scenes/wall_pressure_2d.json')))
    if args.radius:
        scene['particle_radius'] = args.radius
    Tm, Pm = read_measured()
    os.makedirs(args.out, exist_ok=True)
    results = {}
    for name in args.variants.split(','):
        s = json.loads(json.dumps(scene))
        s['solver'].update(VARIANTS[name])
        if s['solver']['method'] in ('pcisph', 'iisph', 'dfsph'):
            s['solver'].pop('speed_of_sound')  # incompressible: no equation of state
        s['name'] = 'wall_pressure_2d_' + name
        folder = os.path.join(args.out, name)
        os.makedirs(folder, exist_ok=True)
        scene_path = os.path.join(folder, 'scene.json')
        with open(scene_path, 'w') as f:
            json.dump(s, f, indent=1)
        probes = os.path.join(folder, 'probes.csv')
        if args.rescore:
            if not os.path.exists(probes):
                sys.exit(f'{name}: no {probes} to rescore')
            T, P = read_probe(probes)
            end = float(s['time']['end']) * np.sqrt(G / H)
            stopped = '' if T[-1] >= end - 0.05 else f'its probes end at T = {T[-1]:.2f} (the scene at {end:.2f})'
            results[name] = (T, P) + metrics(T, P, Tm, Pm) + (stopped,)
            continue
        if os.path.exists(probes):  # a run that fails before writing must not be scored on an old file
            os.remove(probes)
        run = subprocess.run([args.vslsph, 'simulate', scene_path, '--out', folder, '--threads', str(args.threads),
                              '--force'], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        stopped = '' if run.returncode == 0 else (run.stderr.strip().splitlines() or ['exit code %d' % run.returncode])[-1]
        if stopped:
            print(f'{name}: {stopped}', file=sys.stderr)
        if not os.path.exists(probes):
            sys.exit(f'{name}: no probes.csv: {stopped}')
        T, P = read_probe(probes)
        results[name] = (T, P) + metrics(T, P, Tm, Pm) + (stopped,)
    for peer in args.peer:
        label, rest = peer.split('=', 1)
        path, key = rest.rsplit(':', 1)
        series = json.load(open(path))[key]
        T = np.array(series['time']) * np.sqrt(G / H)
        P = np.array(series['values']) / (RHO * G * H)
        results[label] = (T, P) + metrics(T, P, Tm, Pm) + ('',)
    lines = ['| variant | arrival T | rise max (T 2-3.3) | plateau (T 3.3-5) | median (T 3.3-5) | peak 2 (T 5.5-7) at T | '
             'raw max | rms | within 0.1 |',
             '|---|---|---|---|---|---|---|---|---|',
             '| Buchner 2002 (measured) | 2.47-2.49 | 0.69 | 0.54 | | 0.88 at 5.83 | | | |']
    notes = []
    for name, (T, P, m, _, stopped) in results.items():
        lines.append(f"| {name}{' (stopped)' if stopped else ''} | {m['arrival']:.2f} | {m['first_peak']:.2f} | "
                     f"{m['plateau']:.2f} | {m['median']:.2f} | {m['peak2']:.2f} at {m['peak2_T']:.2f} | {m['raw_max']:.2f} | "
                     f"{m['rms']:.3f} | {100 * m['within']:.0f} % |")
        if stopped:
            notes.append(f"{name}: stopped after T = {T[-1]:.2f} (last probe row; {m['points']} measured points "
                         f"reached): {stopped}")
    lines += [''] + notes if notes else []
    table = '\n'.join(lines)
    print(table)
    with open(os.path.join(args.out, 'wall_pressure.md'), 'w') as f:
        f.write(table + '\n')
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, (T, P, m, avg, _) in results.items():
        ax.plot(Tm, avg, label=f"{name} (rms {m['rms']:.2f})", lw=1.2)
    ax.plot(Tm, Pm, 'k^', ms=3, label='Buchner 2002 (measured)')
    ax.set_xlim(2, 7.3)
    ax.set_ylim(-0.2, 1.6)
    ax.set_xlabel('t (g/H)^0.5')
    ax.set_ylabel('p / (rho g H) at P1')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'wall_pressure.png'), dpi=110)


if __name__ == '__main__':
    sys.exit(main())
