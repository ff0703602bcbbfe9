#!/usr/bin/python3
"""Band means of loading_shear_diagnostic's CSVs (the loading study's anterior shift).

usage: /usr/bin/python3 loading_shear_summary.py DIAG_DIR [BASELINE CONTRAST]

Prints, for the flexed band 30-45 deg and 5-deg bins around 30/35/40/45 deg
(samples from t >= 2 s, the analysed second cycle; unfiltered window ends),
each condition's mean and the contrast-minus-baseline difference of the
kinematics, the quadriceps and tendon forces, and the AP (tibia x) forces on
the shank by source; the bundles and muscles whose AP force exceeds 2 N; the
flexing and extending halves; and the AP stiffness and the knee's modes from
the *_modes.csv files.
"""
import csv
import sys

import numpy as np


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def mask(d, lo, hi, half=None):
    m = (d['t'] >= 2) & (d['flex_deg'] >= lo) & (d['flex_deg'] <= hi)
    if half:
        v = np.gradient(d['flex_deg'])
        m &= (v > 0) if half == 'flexing' else (v < 0)
    return m


def mean(d, key, lo, hi, half=None):
    m = mask(d, lo, hi, half)
    return d[key][m].mean() if m.any() else float('nan')


KEYS = ['flex_deg', 'knee_tx_mm', 'knee_ty_mm', 'ap_tibia_mm', 'int_rot_deg', 'patella_rise_mm', 'quad_N', 'pt_N',
        'pt_angle_deg'] + [s + '_x_N' for s in ('load', 'gravity', 'pt', 'muscles', 'lig_other', 'contact', 'ma')] + \
       [s + '_flex_Nm' for s in ('load', 'gravity', 'pt', 'muscles', 'contact')]


def main():
    d = sys.argv[1]
    base, contrast = (sys.argv[2], sys.argv[3]) if len(sys.argv) > 3 else ('elastic', 'inertial')
    B, C = load(f'{d}/{base}.csv'), load(f'{d}/{contrast}.csv')
    for lo, hi in ((30, 45), (27.5, 32.5), (32.5, 37.5), (37.5, 42.5), (42.5, 47.5), (5, 15)):
        print(f'\n### flexion {lo}-{hi} deg\n\n| quantity | {base} | {contrast} | difference |\n|---|---|---|---|')
        for k in KEYS:
            b, c = mean(B, k, lo, hi), mean(C, k, lo, hi)
            print(f'| {k} | {b:.2f} | {c:.2f} | {c - b:.2f} |')
        for k in sorted(x for x in B if x.endswith('_x_N') and (':' in x or x[:7] == 'contact' and x != 'contact_x_N')):
            b, c = mean(B, k, lo, hi), mean(C, k, lo, hi)
            if max(abs(b), abs(c)) > 2:
                print(f'| {k} | {b:.1f} | {c:.1f} | {c - b:.1f} |')
    print('\n### halves (difference)\n')
    for half in ('flexing', 'extending'):
        for lo, hi in ((30, 45), (27.5, 32.5), (42.5, 47.5)):
            print(half, lo, hi, ' '.join(f'{k}={mean(C, k, lo, hi, half) - mean(B, k, lo, hi, half):.2f}'
                                         for k in ('knee_tx_mm', 'quad_N', 'load_x_N', 'pt_x_N', 'muscles_x_N',
                                                   'lig_other_x_N', 'contact_x_N', 'int_rot_deg')))
    print('\n### AP stiffness along the anterior coordinate (N/mm) and the two lowest modes (Hz)\n')
    for name in (base, contrast):
        rows = list(csv.DictReader(open(f'{d}/{name}_modes.csv')))
        for lo, hi in ((5, 15), (27.5, 32.5), (32.5, 37.5), (37.5, 42.5), (42.5, 47.5)):
            sel = [r for r in rows if float(r['t']) >= 2 and lo <= float(r['flex_deg']) <= hi]
            if not sel:
                continue
            first = [r for r in sel if r['mode'] == '0']
            f = lambda k: np.mean([float(r[k]) for r in first])
            modes = [r for r in sel if r['mode'] in ('0', '1')]
            desc = ', '.join(sorted({f"{r['dominant']} {float(r['freq_Hz']):.1f}" for r in modes})[:6])
            print(f'{name} {lo}-{hi}: free {f("ap_stiffness_N_per_mm"):.0f}, held {f("ap_stiffness_held_N_per_mm"):.0f}, '
                  f'passive {f("ap_stiffness_passive_N_per_mm"):.0f}; modes: {desc}')


if __name__ == '__main__':
    main()
