"""python/examples/detect_and_plot.py runs on the 10k Chinese dragon and writes a coloured PLY."""
import os
import pathlib
import subprocess
import sys

import numpy as np

import nrg


def test_detect_and_plot(tmp_path, data_dir):
    mesh = data_dir / "chinese-dragon-10k.off"
    example = pathlib.Path(os.environ.get("NRG_EXAMPLES_DIR", pathlib.Path(__file__).parents[1] / "examples"))
    out = tmp_path / "dragon.ply"
    done = subprocess.run([sys.executable, str(example / "detect_and_plot.py"), str(mesh), "--out", str(out)],
                          capture_output=True, text=True, check=False, env=os.environ.copy())
    assert done.returncode == 0, done.stderr
    assert "structure: " in done.stdout and f"wrote {out}" in done.stdout
    V, F = nrg.read_mesh(str(out))
    V0, F0 = nrg.read_mesh(str(mesh))
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)
    header = out.read_bytes().split(b"end_header")[0].decode()
    assert "property uchar red" in header and "element face" in header
