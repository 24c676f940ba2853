"""mgcd.Simulation against mgcd-pack on the same scenario: state hash, density, checkpoints."""

import json
import logging
import signal
import threading

import numpy as np
import pytest
from conftest import TINY_SCENARIO, run_app

import mgcd


def pack(scenario_file, out, *extra):
    run_app("pack", scenario_file, "--out", out, "--quiet", *extra)
    return json.loads((out / "summary.json").read_text())


def test_state_hash_equals_mgcd_pack(tiny_scenario_file, tiny_scenario, tmp_path):
    summary = pack(tiny_scenario_file, tmp_path / "run", "--threads", "2")
    sim = mgcd.Simulation(tiny_scenario, threads=1)
    assert sim.run_to_end() == "step limit" == summary["end"]
    assert sim.step_count == summary["steps"] == 6000
    assert sim.state_hash == summary["state_hash"]
    assert tiny_scenario.hash == summary["scenario_hash"]
    d = sim.packing_density()
    assert d["value"] == summary["packing_density"]["value"]
    assert d["top"] == summary["packing_density"]["top"]
    assert d["airborne"] == summary["packing_density"]["airborne"]
    assert sim.last_step["contacts"] == summary["contacts"]


def test_thread_count_does_not_change_the_run(tiny_scenario):
    hashes = set()
    for threads in (1, 2):
        sim = mgcd.Simulation(tiny_scenario, threads=threads)
        sim.run(500)
        hashes.add(sim.state_hash)
    assert len(hashes) == 1


def test_from_dict_is_the_same_scenario(tiny_scenario):
    d = {"seed": 3, "species": [{"radius": 0.05, "count": 300}],
         "run": {"growing_steps": 4000, "total_steps": 6000}, "measure": {"below_top": 0.1},
         "output": {"frame_interval": 1000, "checkpoint_interval": 0, "progress_interval": 0.0}}
    sc = mgcd.Scenario.from_dict(d)
    assert sc.hash == tiny_scenario.hash and sc.source == "<dict>"
    assert mgcd.Scenario.from_toml(TINY_SCENARIO).hash == tiny_scenario.hash
    assert (sc.dt, sc.growing_steps, sc.total_steps, sc.below_top) == (1e-5, 4000, 6000, 0.1)


def test_views(tiny_scenario):
    sim = mgcd.Simulation(tiny_scenario)
    sim.run(100)
    pos, radii, ids = sim.positions, sim.radii, sim.ids
    assert pos.shape == (300, 3) and pos.dtype == np.float64
    assert radii.shape == (300,) and ids.dtype == np.uint64 and sim.species.dtype == np.uint32
    for v in (pos, sim.velocities, sim.angular_velocities, sim.forces, sim.torques, radii,
              sim.target_radii, ids):
        assert not v.flags.writeable and not v.flags.owndata
        with pytest.raises(ValueError):
            v[0] = 0
    # a view, not a copy: two reads give the same memory, and it follows a step in place
    assert np.shares_memory(sim.positions, pos)
    assert sorted(ids.tolist()) == list(range(300))
    np.testing.assert_array_equal(sim.target_radii, 0.05)
    assert np.all(radii < 0.05)  # still growing
    before = radii.copy()
    sim.step()
    if np.shares_memory(sim.radii, radii):  # no renumbering in this step
        assert np.all(radii > before)  # the radii grew in place
    # a view keeps its simulation alive
    view = sim.positions
    del sim
    assert np.isfinite(view).all()


def test_contacts_and_coordination(tiny_scenario):
    sim = mgcd.Simulation(tiny_scenario)
    sim.run_to_end()
    c = sim.contacts()
    n_wall = int(np.sum(c["j"] == -1))
    assert len(c["i"]) == sim.last_step["contacts"] + sim.last_step["wall_contacts"]
    assert n_wall == sim.last_step["wall_contacts"] > 0
    assert np.all(c["overlap"] > 0) and c["shift"].shape == (len(c["i"]), 3)
    coord = sim.coordination()
    expected = np.bincount(c["i"], minlength=len(sim)) + np.bincount(
        c["j"][c["j"] >= 0], minlength=len(sim))
    np.testing.assert_array_equal(coord, expected)
    z, phi = sim.density_profile()
    assert len(z) == len(phi) > 0 and np.all((phi >= 0) & (phi < 1))
    assert z[1] - z[0] == pytest.approx(0.05)


def test_checkpoint_round_trip(tiny_scenario, tmp_path):
    whole = mgcd.Simulation(tiny_scenario)
    whole.run_to_end()
    part = mgcd.Simulation(tiny_scenario, threads=2)
    part.run(3000)
    ck = tmp_path / "ck.bin"
    part.save_checkpoint(ck)
    with pytest.raises(ValueError, match="exists"):
        part.save_checkpoint(ck)
    resumed = mgcd.Simulation.resume(tiny_scenario, ck, threads=1)
    assert resumed.step_count == 3000 and resumed.state_hash == part.state_hash
    resumed.run_to_end()
    assert resumed.state_hash == whole.state_hash
    other = mgcd.Scenario.from_toml(TINY_SCENARIO.replace("seed = 3", "seed = 4"))
    with pytest.raises(ValueError, match="belongs to another scenario"):
        mgcd.Simulation.resume(other, ck)
    ck.write_bytes(ck.read_bytes()[:100])
    with pytest.raises(ValueError, match="ck.bin"):
        mgcd.Simulation.resume(tiny_scenario, ck)


def test_resume_from_mgcd_pack_checkpoint(tiny_scenario_file, tiny_scenario, tmp_path):
    summary = pack(tiny_scenario_file, tmp_path / "run")
    sim = mgcd.Simulation.resume(tiny_scenario, tmp_path / "run" / "checkpoint.bin")
    assert sim.step_count == 6000 and sim.state_hash == summary["state_hash"]


def test_progress_callback_and_logging(tiny_scenario, caplog):
    seen = []
    sim = mgcd.Simulation(tiny_scenario)
    sim.run(250, progress=seen.append, progress_every=100)
    assert [d["step"] for d in seen] == [100, 200]
    assert seen[0]["stage"] == "growing" and seen[0]["steps_per_second"] > 0
    with caplog.at_level(logging.INFO, logger="mgcd"):
        sim.run(100, progress_every=50)
    assert [r.getMessage().split()[1] for r in caplog.records] == ["300", "350"]

    def stop(d):
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        sim.run(500, progress=stop, progress_every=10)
    assert sim.step_count == 360


def test_keyboard_interrupt_leaves_the_state_intact(tiny_scenario):
    long_run = mgcd.Scenario.from_toml(TINY_SCENARIO.replace("total_steps = 6000",
                                                             "total_steps = 10000000"))
    sim = mgcd.Simulation(long_run)
    timer = threading.Timer(0.5, signal.raise_signal, (signal.SIGINT,))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run_to_end()
    finally:
        timer.cancel()
    k = sim.step_count
    assert 0 < k < 10000000 and sim.status == "running"
    # the state is that of exactly k whole steps
    again = mgcd.Simulation(long_run)
    again.run(k)
    assert again.state_hash == sim.state_hash
    sim.step()  # and it goes on
    assert sim.step_count == k + 1


def test_blow_up_raises_simulation_error():
    sc = mgcd.Scenario.from_dict({"species": [{"radius": 0.05, "count": 50}],
                                  "run": {"growing_steps": 0, "total_steps": 100,
                                          "dt": 1e-3, "max_speed": 0.5}})
    sim = mgcd.Simulation(sc)
    with pytest.raises(mgcd.SimulationError, match="step"):
        sim.run_to_end()
    assert sim.status == "error"
    assert issubclass(mgcd.SimulationError, RuntimeError)
