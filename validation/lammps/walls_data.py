#!/usr/bin/python3
"""Initial configuration of the rough-walls layer for LAMMPS (read_data, atom_style sphere).

Lengths in units of the small diameter (d_small = 1, d_large = size_ratio): LAMMPS's units
in validation/lammps/. The construction follows the rules of gouge's walls scene
(docs/dem.md, "Drive walls"), written here independently:
  - L_x is given (the driver passes gouge's L_x so that both codes have the same width);
  - each wall is n_w = floor(L_x / D̄) disks, D̄ = (1 + size_ratio)/2 the number-mean
    diameter, each small or large with probability 1/2, in a random order, their centres on
    one line and spaced by c (r_k + r_{k+1}) with c = L_x / Σ(r_k + r_{k+1}), so that they
    tile the periodic width with gaps no free disk can pass;
  - the free disks (50:50 by number) are placed by random sequential addition, largest
    first, at packing fraction phi_init in a gap of height aspect * L_x between the
    walls' inner edges.
Types: 1 free, 2 bottom wall, 3 top wall. Prints the bottom and top wall lines and the top
wall's total mass (density 1 per area) as "key value" lines for the driver.
"""
import argparse
import math

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, required=True, help="free disks")
    ap.add_argument("--lx", type=float, required=True, help="width [d_small]")
    ap.add_argument("--size-ratio", type=float, default=1.4)
    ap.add_argument("--aspect", type=float, default=1.0)
    ap.add_argument("--phi-init", type=float, default=0.5)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    ds, dl = 1.0, a.size_ratio
    dbar = 0.5 * (ds + dl)
    n_small = (a.n + 1) // 2
    d_free = np.array([ds] * n_small + [dl] * (a.n - n_small))
    lx = a.lx
    n_w = max(3, int(math.floor(lx / dbar)))
    walls = []
    rw_max = 0.0
    for _ in range(2):
        rad = 0.5 * np.where(rng.random(n_w) < 0.5, ds, dl)
        rw_max = max(rw_max, rad.max())
        pair = rad + np.roll(rad, -1)
        c = lx / pair.sum()
        x0 = lx * rng.random()
        xs = (x0 + c * np.concatenate(([0.0], np.cumsum(pair)[:-1]))) % lx
        walls.append((xs, rad))
    free_area = np.sum(math.pi * d_free**2 / 4)
    h_free = free_area / (a.phi_init * lx)  # the gap at phi_init (aspect * L_x when L_x is gouge's)
    y_lo, y_hi = rw_max, rw_max + h_free
    # random sequential addition, largest first, with a cell grid for the overlap test
    order = np.argsort(-d_free, kind="stable")
    cell = dl
    ncx = max(1, int(lx / cell))
    cells = {}
    xs_f = np.zeros(a.n)
    ys_f = np.zeros(a.n)
    for idx in order:
        r = 0.5 * d_free[idx]
        for _ in range(1000000):
            x = lx * rng.random()
            y = y_lo + r + (h_free - 2 * r) * rng.random()
            cx, cy = int(x / lx * ncx) % ncx, int((y - y_lo) / cell)
            ok = True
            for qx in (cx - 1, cx, cx + 1):
                for qy in (cy - 1, cy, cy + 1):
                    for b in cells.get((qx % ncx, qy), ()):
                        dx = x - xs_f[b]
                        dx -= lx * round(dx / lx)
                        dy = y - ys_f[b]
                        rr = r + 0.5 * d_free[b]
                        if dx * dx + dy * dy < rr * rr:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                xs_f[idx], ys_f[idx] = x, y
                cells.setdefault((cx, cy), []).append(idx)
                break
        else:
            raise SystemExit("walls_data.py: random sequential addition failed; lower --phi-init")
    y_bottom, y_top = 0.0, 2 * rw_max + h_free
    rows = []
    for k in range(a.n):
        rows.append((1, d_free[k], xs_f[k], ys_f[k]))
    for t, (xs, rad) in zip((2, 3), walls):
        yw = y_bottom if t == 2 else y_top
        for x, r in zip(xs, rad):
            rows.append((t, 2 * r, x, yw))
    ylo_box, yhi_box = y_bottom - 2 * dl, y_top + 2 * dl
    with open(a.out + ".tmp", "w") as f:
        f.write("rough-walls layer (validation/lammps/walls_data.py), lengths in d_small\n\n")
        f.write(f"{len(rows)} atoms\n3 atom types\n\n")
        f.write(f"0 {lx:.17g} xlo xhi\n{ylo_box:.17g} {yhi_box:.17g} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        for i, (t, d, x, y) in enumerate(rows, start=1):
            f.write(f"{i} {t} {d:.17g} 1.0 {x:.17g} {y:.17g} 0.0\n")
    import os
    os.replace(a.out + ".tmp", a.out)
    top_mass = float(np.sum(math.pi * walls[1][1] ** 2))
    print(f"n_wall {n_w}\ny_top {y_top:.17g}\ntop_disk_mass {top_mass:.17g}")


if __name__ == "__main__":
    main()
