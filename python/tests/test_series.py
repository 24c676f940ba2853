"""mgcd.read_series on an mgcd-pack run folder: the frames by time, equal to the live run."""

import numpy as np
import pytest
from conftest import run_app

import mgcd


def test_read_series_matches_the_simulation(tiny_scenario_file, tiny_scenario, tmp_path):
    pytest.importorskip("vtkmodules.vtkIOXML")
    out = tmp_path / "run"
    run_app("pack", tiny_scenario_file, "--out", out, "--quiet")
    frames = mgcd.read_series(out)
    assert [f.step for f in frames] == [0, 1000, 2000, 3000, 4000, 5000, 6000]
    times = [f.time for f in frames]
    assert times == sorted(times) and times[-1] == pytest.approx(0.06)
    sim = mgcd.Simulation(tiny_scenario)
    sim.run_to_end()
    last = frames[-1]
    assert last.positions.shape == (300, 3)
    for name in ("id", "radius", "type", "velocity", "omega", "force", "coordination",
                 "grid_level"):
        assert name in last.arrays
    # same particles, bitwise, matched by id
    order = np.argsort(last["id"])
    sim_order = np.argsort(sim.ids)
    np.testing.assert_array_equal(last.positions[order], sim.positions[sim_order])
    np.testing.assert_array_equal(last["radius"][order], sim.radii[sim_order])
    np.testing.assert_array_equal(last["coordination"][order], sim.coordination()[sim_order])


def test_read_series_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="series.pvd"):
        mgcd.read_series(tmp_path)
    (tmp_path / "series.pvd").write_text("<VTKFile><Collection><DataSet timestep='0' "
                                         "file='frames/missing.vtu'/></Collection></VTKFile>")
    with pytest.raises(FileNotFoundError, match="missing.vtu"):
        mgcd.read_series(tmp_path)
    (tmp_path / "series.pvd").write_text("<VTKFile><Collection>")
    with pytest.raises(ValueError, match="series.pvd"):
        mgcd.read_series(tmp_path)
