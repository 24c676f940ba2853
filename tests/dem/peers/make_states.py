#!/usr/bin/env python3
"""The inputs of the DEM comparison with LAMMPS and LIGGGHTS (docs/performance.md, "DEM against
LIGGGHTS and LAMMPS"): initial states as LAMMPS data files, the model's coefficients for each
peer, and data files made from a peer's dump (for the later windows).

    make_states.py initial M|B [--out DIR] [--n N] [--nb NB --ns NS] [--seed S]
    make_states.py models [--out DIR]
    make_states.py from-dump DUMP OUT [--step STEP] [--types T]

initial: case M, N spheres of R = 5 cm (default 10,000), on a jittered simple cubic lattice
  whose box holds twice the spheres' volume and is twice as high as wide; case B, NB spheres of
  R = 5 cm on such a lattice (default 200) and NS of R = 5 mm (default 60,000) placed at random
  where they touch nothing (random sequential addition). Every sphere gets a random velocity,
  each component uniform in [-0.5, 0.5] m/s. Writes DIR/data.M or DIR/data.B (atom_style sphere:
  id type diameter density x y z, then Velocities), with one atom type more than the spheres
  have (LIGGGHTS gives the wall a type of its own).
models: the damping that gives every contact (pair or wall) the head-on restitution e = 0.3
  under k_n = 1e7 N/m, for each peer: DIR/model.lammps (LAMMPS variables) and
  DIR/mat_M.liggghts, DIR/mat_B.liggghts (LIGGGHTS per-type-pair properties).
from-dump: one snapshot of a LAMMPS custom dump (columns id type radius x y z vx vy vz, as
  in.lammps writes them) as a data file both peers and mgcd read; the last one unless --step.
  Contact histories are not carried over.
Pure Python 3 (no NumPy): the same seed gives the same files on every machine.
"""
import argparse
import math
import os
import random
import sys

DENSITY = 7800.0  # kg/m^3, steel (the paper's Table I)
K_N = 1.0e7       # N/m, normal and tangential stiffness
MU = 0.5          # Coulomb friction, pairs and floor
RESTITUTION = 0.3
V_MAX = 0.5       # m/s, the initial velocity components' bound
R_BIG, R_SMALL = 0.05, 0.005


def sphere_mass(r):
    return DENSITY * 4.0 / 3.0 * math.pi * r ** 3


def damping_ratio(e):
    """zeta of a linear spring-dashpot whose head-on restitution is e."""
    return -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)


# --- initial states --------------------------------------------------------------------------

class Grid:
    """Spheres binned in cubic cells of side `cell` over a box periodic in x and y."""

    def __init__(self, lx, ly, cell):
        self.lx, self.ly = lx, ly
        self.nx, self.ny = max(1, int(lx / cell)), max(1, int(ly / cell))
        self.cx, self.cy, self.cz = lx / self.nx, ly / self.ny, cell
        self.cells = {}

    def key(self, p):
        return (int(p[0] / self.cx) % self.nx, int(p[1] / self.cy) % self.ny, int(p[2] / self.cz))

    def add(self, p, r):
        self.cells.setdefault(self.key(p), []).append((p, r))

    def touches(self, p, r, reach):
        """Whether a sphere (p, r) overlaps a binned one; `reach` cells around p's are searched."""
        kx, ky, kz = self.key(p)
        for dx in range(-reach, reach + 1):
            for dy in range(-reach, reach + 1):
                for dz in range(-reach, reach + 1):
                    for q, s in self.cells.get(((kx + dx) % self.nx, (ky + dy) % self.ny, kz + dz),
                                               ()):
                        ddx = p[0] - q[0]
                        ddy = p[1] - q[1]
                        ddx -= self.lx * round(ddx / self.lx)
                        ddy -= self.ly * round(ddy / self.ly)
                        ddz = p[2] - q[2]
                        if ddx * ddx + ddy * ddy + ddz * ddz < (r + s) ** 2:
                            return True
        return False


def jittered_lattice(count, r, side, rng):
    """`count` sites of a simple cubic lattice of pitch `side` / n (lowest layers first), each
    moved at random within its cell's free space; returns the centres and the lattice's shape."""
    n = max(1, int(side / (2.0 * r * 1.01)))
    pitch = side / n
    layers = math.ceil(count / (n * n))
    free = 0.45 * (pitch - 2.0 * r)
    sites = []
    for k in range(layers):
        for i in range(n):
            for j in range(n):
                if len(sites) == count:
                    return sites, n, layers, pitch
                sites.append([(i + 0.5) * pitch + rng.uniform(-free, free),
                              (j + 0.5) * pitch + rng.uniform(-free, free),
                              (k + 0.5) * pitch + rng.uniform(-free, free)])
    return sites, n, layers, pitch


def case_m(n, rng):
    volume = n * 4.0 / 3.0 * math.pi * R_BIG ** 3
    # A square box twice as high as wide holding twice the spheres' volume has side L with
    # 2 L^3 = 2 volume; a whole number of lattice cells per side, with a 1.5 % gap per cell.
    per_side = int(volume ** (1.0 / 3.0) / (2.0 * R_BIG * 1.001))
    side = per_side * 2.0 * R_BIG * 1.0155
    sites, _, layers, pitch = jittered_lattice(n, R_BIG, side, rng)
    height = layers * pitch
    spheres = [(p, R_BIG, 1) for p in sites]
    return side, height, spheres, 1


def case_b(nb, ns, rng):
    volume = (nb * R_BIG ** 3 + ns * R_SMALL ** 3) * 4.0 / 3.0 * math.pi
    side = volume ** (1.0 / 3.0)
    height = 2.0 * side
    sites, _, _, _ = jittered_lattice(nb, R_BIG, side, rng)
    big = Grid(side, side, 2.0 * R_BIG)
    for p in sites:
        big.add(p, R_BIG)
    small = Grid(side, side, 2.0 * R_SMALL)
    placed = []
    tries = 0
    while len(placed) < ns:
        tries += 1
        if tries > 200 * ns:
            sys.exit(f"case B: placed only {len(placed)} of {ns} small spheres; the box is too full")
        p = [rng.uniform(0.0, side), rng.uniform(0.0, side), rng.uniform(R_SMALL, height - R_SMALL)]
        if big.touches(p, R_SMALL, 1) or small.touches(p, R_SMALL, 1):
            continue
        small.add(p, R_SMALL)
        placed.append(p)
    spheres = [(p, R_BIG, 1) for p in sites] + [(p, R_SMALL, 2) for p in placed]
    return side, height, spheres, 2


def write_data(path, title, side, ztop, spheres, types, velocities):
    with open(path, "w") as f:
        f.write(f"{title}\n\n{len(spheres)} atoms\n{types + 1} atom types\n\n")
        f.write(f"0.0 {side:.9f} xlo xhi\n0.0 {side:.9f} ylo yhi\n0.0 {ztop:.9f} zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        for k, (p, r, t) in enumerate(spheres, 1):
            f.write(f"{k} {t} {2.0 * r:.9g} {DENSITY:.1f} {p[0]:.9f} {p[1]:.9f} {p[2]:.9f}\n")
        f.write("\nVelocities\n\n")
        for k, v in enumerate(velocities, 1):
            f.write(f"{k} {v[0]:.6f} {v[1]:.6f} {v[2]:.6f} 0 0 0\n")


def initial(a):
    rng = random.Random(a.seed)
    if a.case == "M":
        side, height, spheres, types = case_m(a.n, rng)
    else:
        side, height, spheres, types = case_b(a.nb, a.ns, rng)
    velocities = [[rng.uniform(-V_MAX, V_MAX) for _ in range(3)] for _ in spheres]
    vol = sum(4.0 / 3.0 * math.pi * r ** 3 for _, r, _ in spheres)
    path = os.path.join(a.out, f"data.{a.case}")
    write_data(path, f"mgcd peer comparison, case {a.case}, seed {a.seed}", side, 1.05 * height,
               spheres, types, velocities)
    print(f"{path}: {len(spheres)} spheres, box {side:.4f} x {side:.4f} x {height:.4f} m, "
          f"box / spheres' volume {side * side * height / vol:.3f}")


# --- the model's coefficients ----------------------------------------------------------------

def tsuji_alpha(c):
    """LAMMPS granular 'damping tsuji': eta = alpha(c) sqrt(m_eff k_n) (the LAMMPS manual's fit)."""
    return (1.2728 - 4.2783 * c + 11.087 * c ** 2 - 22.348 * c ** 3 + 27.467 * c ** 4
            - 18.022 * c ** 5 + 4.8218 * c ** 6)


def tsuji_coefficient(e):
    """The c whose alpha(c) is 2 zeta(e): then every contact has restitution e."""
    want = 2.0 * damping_ratio(e)
    lo, hi = 0.0, 1.0  # alpha falls from 1.27 to 0 on [0, 1]
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > want:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def liggghts_gamman(m_i, m_j):
    """hooke/stiffness without absolute damping: F = gamman m_eff v_n, so gamman =
    2 zeta sqrt(k_n / m_eff); the wall (m_j = None) has m_eff = m_i."""
    m_eff = m_i if m_j is None else m_i * m_j / (m_i + m_j)
    return 2.0 * damping_ratio(RESTITUTION) * math.sqrt(K_N / m_eff)


def write_liggghts(path, radii):
    n = len(radii) + 1  # the last type is the wall
    masses = [sphere_mass(r) for r in radii] + [None]
    gamman = []
    for i in range(n):
        for j in range(n):
            mi, mj = masses[i], masses[j]
            if mi is None and mj is None:
                gamman.append(0.0)  # wall-wall: never in contact
            elif mi is None:
                gamman.append(liggghts_gamman(mj, None))
            else:
                gamman.append(liggghts_gamman(mi, mj))
    cells = n * n

    def row(values):
        return " ".join(f"{v:.6g}" for v in values)

    with open(path, "w") as f:
        f.write(f"# make_states.py models: k_n = k_t = {K_N:g} N/m, mu = {MU}, restitution "
                f"{RESTITUTION} on every pair and the wall (type {n})\n")
        f.write(f"variable wtype equal {n}\n")
        f.write(f"fix m1 all property/global kn peratomtypepair {n} {row([K_N] * cells)}\n")
        f.write(f"fix m2 all property/global kt peratomtypepair {n} {row([K_N] * cells)}\n")
        f.write(f"fix m3 all property/global gamman peratomtypepair {n} {row(gamman)}\n")
        f.write(f"fix m4 all property/global gammat peratomtypepair {n} {row([0.0] * cells)}\n")
        f.write(f"fix m5 all property/global coefficientFriction peratomtypepair {n} "
                f"{row([MU] * cells)}\n")


def models(a):
    m = sphere_mass(R_BIG)
    lammps = os.path.join(a.out, "model.lammps")
    with open(lammps, "w") as f:
        f.write("# make_states.py models: the damping of in.lammps for restitution "
                f"{RESTITUTION}\n")
        f.write("# gran/hooke/history multiplies gamman by m_eff: exact for two big spheres "
                "(case M)\n")
        f.write(f"variable gamman equal {2.0 * damping_ratio(RESTITUTION) * math.sqrt(K_N / (m / 2)):.9g}\n")
        f.write("# granular hooke, damping tsuji: eta = alpha(c) sqrt(m_eff k_n), the same "
                "restitution for every contact\n")
        f.write(f"variable tsuji equal {tsuji_coefficient(RESTITUTION):.9g}\n")
    write_liggghts(os.path.join(a.out, "mat_M.liggghts"), [R_BIG])
    write_liggghts(os.path.join(a.out, "mat_B.liggghts"), [R_BIG, R_SMALL])
    print(f"{lammps}, mat_M.liggghts, mat_B.liggghts in {a.out}")


# --- data files from a dump -------------------------------------------------------------------

def snapshots(path):
    """(step, bounds, columns, rows) of every snapshot of a LAMMPS text dump."""
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            bounds = [tuple(map(float, lines[k + 5 + a].split()[:2])) for a in range(3)]
            columns = lines[k + 8].split()[2:]
            rows = [lines[k + 9 + i].split() for i in range(n)]
            yield step, bounds, columns, rows
            k += 9 + n
        else:
            k += 1


def from_dump(a):
    chosen = None
    for snap in snapshots(a.dump):
        if a.step is None or snap[0] == a.step:
            chosen = snap
    if chosen is None:
        sys.exit(f"{a.dump}: no snapshot" + (f" at step {a.step}" if a.step is not None else ""))
    step, bounds, columns, rows = chosen
    col = {c: i for i, c in enumerate(columns)}
    for need in ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"):
        if need not in col:
            sys.exit(f"{a.dump}: the dump has no column '{need}' (columns: {' '.join(columns)})")
    rows.sort(key=lambda r: int(r[col["id"]]))
    types = a.types if a.types else max(int(r[col["type"]]) for r in rows)
    ztop = 1.02 * max(float(r[col["z"]]) + float(r[col["radius"]]) for r in rows)
    (x0, x1), (y0, y1) = bounds[0], bounds[1]
    with open(a.out, "w") as f:
        f.write(f"mgcd peer comparison, from {os.path.basename(a.dump)} at step {step}\n\n")
        f.write(f"{len(rows)} atoms\n{types + 1} atom types\n\n")
        f.write(f"{x0:.9f} {x1:.9f} xlo xhi\n{y0:.9f} {y1:.9f} ylo yhi\n0.0 {ztop:.9f} zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        for r in rows:
            f.write(f"{r[col['id']]} {r[col['type']]} {2.0 * float(r[col['radius']]):.9g} "
                    f"{DENSITY:.1f} {r[col['x']]} {r[col['y']]} {r[col['z']]}\n")
        f.write("\nVelocities\n\n")
        for r in rows:
            f.write(f"{r[col['id']]} {r[col['vx']]} {r[col['vy']]} {r[col['vz']]} 0 0 0\n")
    print(f"{a.out}: {len(rows)} spheres from step {step} of {a.dump}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    i = sub.add_parser("initial", help="an initial state: case M or B")
    i.add_argument("case", choices=["M", "B"])
    i.add_argument("--out", default=".", help="folder of the data file")
    i.add_argument("--n", type=int, default=10000, help="case M: spheres of R = 5 cm")
    i.add_argument("--nb", type=int, default=200, help="case B: spheres of R = 5 cm")
    i.add_argument("--ns", type=int, default=60000, help="case B: spheres of R = 5 mm")
    i.add_argument("--seed", type=int, default=1)
    m = sub.add_parser("models", help="the peers' damping coefficients")
    m.add_argument("--out", default=".")
    d = sub.add_parser("from-dump", help="a data file from a LAMMPS dump")
    d.add_argument("dump")
    d.add_argument("out")
    d.add_argument("--step", type=int, default=None, help="the snapshot's step (default: last)")
    d.add_argument("--types", type=int, default=0,
                   help="sphere types (default: the largest type in the dump)")
    a = ap.parse_args()
    {"initial": initial, "models": models, "from-dump": from_dump}[a.what](a)


if __name__ == "__main__":
    main()
