"""cmake --install puts the module in the interpreter's site-packages under the prefix, where
it imports and works without the build folder."""
import os
import subprocess
import sys

import pytest


def test_installed_module_imports_from_the_prefix(tmp_path):
    build, relative = os.environ.get("BSPLINE_BUILD_DIR"), os.environ.get("BSPLINE_PYTHON_INSTALL_DIR")
    if not build or not relative:
        pytest.skip("BSPLINE_BUILD_DIR / BSPLINE_PYTHON_INSTALL_DIR are not set (ctest sets them)")
    done = subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    site = tmp_path / relative
    assert (site / "bspline_vk" / "__init__.py").exists()
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    environment["PYTHONPATH"] = str(site)
    script = ("import bspline_vk as bv, numpy as np; s = bv.make_interp_spline(np.arange(5.0), np.arange(5.0) ** 2); "
              "print(bv.__file__); print(float(s(2.5)))")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=environment, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    where, value = run.stdout.split()
    assert where.startswith(str(site))
    assert float(value) == pytest.approx(6.25, rel=1e-14)
