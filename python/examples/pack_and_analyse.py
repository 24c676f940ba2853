#!/usr/bin/python3
"""Pack a small binary bed from Python, analyse it, and plot it.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/pack_and_analyse.py [OUT_DIR]

Builds a scenario from a dict (the TOML's keys), runs it with progress through `logging`,
checkpoints it half way, then measures the packing: Eq. 17's density, the coordination
histogram, phi(z), and the contact network again from the final positions with
mgcd.detect_spheres. Writes OUT_DIR/analysis.png (default: runs/python-example).
"""

import logging
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mgcd  # noqa: E402


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/python-example")
    out.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s")

    scenario = mgcd.Scenario.from_dict({
        "seed": 7,
        "species": [{"name": "big", "radius": 0.05, "count": 200},
                    {"name": "small", "radius": 0.02, "count": 1500}],
        "run": {"growing_steps": 8000, "total_steps": 40000},
        "measure": {"below_top": 0.1},
    })
    sim = mgcd.Simulation(scenario)
    print(f"{len(sim)} spheres in a {sim.box[0]:.3f} x {sim.box[1]:.3f} m box, "
          f"scenario {scenario.hash}")
    sim.run(20000, progress_every=5000)      # logged to the "mgcd" logger
    sim.save_checkpoint(out / "half.bin", overwrite=True)
    sim.run_to_end(progress_every=5000)
    rho = sim.packing_density()
    print(f"Eq. 17 packing density {rho['value']:.4f} (plane at {rho['plane']:.3f} m), "
          f"state {sim.state_hash}")

    # The same run, resumed from the checkpoint: bitwise the same end.
    again = mgcd.Simulation.resume(scenario, out / "half.bin")
    again.run_to_end()
    print(f"resumed from step 20000: same state: {again.state_hash == sim.state_hash}")

    coordination = sim.coordination()
    z, phi = sim.density_profile(dz=0.02)

    # Contacts from the positions alone (periodic in x and y), with the exact sphere test.
    lx, ly, height = sim.box
    top = float(np.max(sim.positions[:, 2] + sim.radii))
    pairs, shifts = mgcd.detect_spheres(np.array(sim.positions), np.array(sim.radii),
                                        domain=(0, 0, -1, lx, ly, max(height, top) + 1),
                                        periodic="xy")
    c = sim.contacts()
    print(f"{len(pairs)} touching pairs from detect_spheres, "
          f"{int(np.sum(c['j'] >= 0))} pair contacts in the simulation")

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    big = sim.species == 0
    bins = np.arange(coordination.max() + 2) - 0.5
    a.hist([coordination[big], coordination[~big]], bins=bins, label=["big", "small"])
    a.set_xlabel("contacts per sphere (floor included)")
    a.set_ylabel("spheres")
    a.legend()
    b.plot(phi, z + 0.01)
    b.axhline(rho["plane"], ls="--", c="gray", label="Eq. 17 plane")
    b.set_xlabel("phi(z)")
    b.set_ylabel("z (m)")
    b.legend()
    fig.suptitle(f"{len(sim)} spheres, Eq. 17 density {rho['value']:.3f}")
    fig.tight_layout()
    fig.savefig(out / "analysis.png", dpi=110)
    print(f"wrote {out / 'analysis.png'}")


if __name__ == "__main__":
    main()
