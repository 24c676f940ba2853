#!/usr/bin/python3
"""Packing regression (ctest label "slow"): the paper's protocol at a reduced scale.

    test_packing_slow.py SWEEP_SCRIPT MGCD_PACK

2,000 spheres of R = 5 cm in the paper's box (volume 2 x the spheres', height 2 x side), grown
over 2 x 10^4 steps, settled until the kinetic energy is below 10^-3 J per sphere (at most
1.5 x 10^5 steps), Eq. 17 plane 0.3 m x (2000 / 10^4)^(1/3) = 0.175 m under the top -- run
twice through mgcd-sweep, frictionless and with mu_pp = 0.3. Expected (README, "Packing
results"): the frictionless bed in the band PHI0_BAND around the paper's 0.636 (wider than the
10^4-sphere reproduction: a smaller bed has a larger wall and surface share and more scatter),
and friction loosening the packing by more than 0.02, as frictional random packings do
(Silbert 2010: ~0.59-0.60 at mu = 0.3).
"""

import csv
import subprocess
import sys
import tempfile
from pathlib import Path

PHI0_BAND = (0.620, 0.645)
MIN_FRICTION_DROP = 0.02

BASE = """seed = 11
[box]
volume_factor = 2.0
aspect = 2.0
[[species]]
radius = 0.05
count = 2000
density = 7800.0
[material]
k_n = 1.0e7
k_s = 1.0e7
damping = "hysteretic"
gamma_n = 0.7
mu_pp = 0.0
mu_wall = 0.5
[run]
dt = 1.0e-5
growing_steps = 20_000
total_steps = 150_000
settled_ke_per_particle = 1.0e-3
skin = 0.005
[measure]
below_top = 0.175
[output]
frame_interval = 0
checkpoint_interval = 0
history_interval = 5_000
progress_interval = 0
"""

SWEEP = """base = "base.toml"
folder = "out"
plot = "mu"
[[points]]
name = "mu0"
set = { "material.mu_pp" = 0.0 }
[[points]]
name = "mu0.3"
set = { "material.mu_pp" = 0.3 }
"""


def main() -> int:
    script, pack = (str(Path(a).resolve()) for a in sys.argv[1:3])
    with tempfile.TemporaryDirectory(prefix="mgcd-packing-slow-") as tmp:
        d = Path(tmp)
        (d / "base.toml").write_text(BASE)
        (d / "sweep.toml").write_text(SWEEP)
        r = subprocess.run([sys.executable, script, "run", "sweep.toml", "-j", "2",
                            "--threads", "1", "--pack", pack], cwd=d, capture_output=True,
                           text=True)
        print(r.stdout, r.stderr, sep="\n")
        if r.returncode != 0:
            print(f"FAIL: mgcd-sweep exited {r.returncode}")
            return 1
        with open(d / "out" / "results.csv") as f:
            phi = {row["point"]: float(row["phi"]) for row in csv.DictReader(f)}
    ok = True
    lo, hi = PHI0_BAND
    if not lo <= phi["mu0"] <= hi:
        print(f"FAIL: frictionless phi = {phi['mu0']:.4f} outside [{lo}, {hi}]")
        ok = False
    drop = phi["mu0"] - phi["mu0.3"]
    if drop <= MIN_FRICTION_DROP:
        print(f"FAIL: phi(mu=0) - phi(mu=0.3) = {drop:.4f}, expected > {MIN_FRICTION_DROP}")
        ok = False
    print(f"phi(mu=0) = {phi['mu0']:.4f}, phi(mu=0.3) = {phi['mu0.3']:.4f}, drop {drop:.4f}: "
          f"{'ok' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
