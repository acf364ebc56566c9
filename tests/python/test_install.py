"""`cmake --install` puts the package where the interpreter imports it from, without the build tree."""
import os
import subprocess
import sys

import pytest


def test_install_and_import(tmp_path):
    build, cmake = os.environ.get("NEEDLESTEER_BINARY_DIR"), os.environ.get("NEEDLESTEER_CMAKE", "cmake")
    if not build:
        pytest.skip("NEEDLESTEER_BINARY_DIR not set (ctest sets it)")
    subprocess.run([cmake, "--install", build, "--prefix", str(tmp_path)], check=True, capture_output=True)
    site = [os.path.join(root) for root, dirs, _ in os.walk(tmp_path) if "needlesteer" in dirs]
    assert len(site) == 1 and site[0].endswith("dist-packages"), site
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site[0]
    code = "import needlesteer, needlesteer.gym, needlesteer.policy; print(needlesteer.__file__)"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, env=env,
                         cwd=str(tmp_path)).stdout
    assert out.startswith(site[0])
