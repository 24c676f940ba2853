"""`cmake --install` puts a working package into the site-packages folder under the prefix."""

import os
import subprocess
import sys
from pathlib import Path

import pytest


def test_installed_package_imports(tmp_path):
    cmake, build = os.environ.get("MGCD_CMAKE"), os.environ.get("MGCD_BUILD_DIR")
    if not cmake or not build:
        pytest.skip("MGCD_CMAKE / MGCD_BUILD_DIR not set: run under ctest")
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", tmp_path],
                   check=True, capture_output=True, timeout=120)
    site = tmp_path / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    assert (site / "mgcd" / "__init__.py").is_file() and (site / "mgcd" / "_mgcd.pyi").is_file()
    env = dict(os.environ, PYTHONPATH=str(site))
    code = ("import mgcd, numpy as np; "
            "print(mgcd.__file__); "
            "print(len(mgcd.detect(np.array([[0, 0, 0, 1, 1, 1], [0.5, 0.5, 0.5, 2, 2, 2.0]]))))")
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path, check=True,
                         capture_output=True, text=True, timeout=60).stdout.split()
    assert Path(out[0]).is_relative_to(site) and out[1] == "1"
