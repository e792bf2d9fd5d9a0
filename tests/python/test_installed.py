"""`meson install` puts the package into the interpreter's site-packages: installed into a
staging folder (--destdir), the package is imported from there alone (not from the build
tree), its extension finds the staged libhoplite through its $ORIGIN rpath, and a run gives
the build tree's results bit for bit."""
import glob
import os
import subprocess
import sys
import sysconfig

import hoplite
from conftest import STEP

BUILD = os.environ.get("HOPLITE_BUILD_ROOT")


def test_installed_package(tmp_path):
    assert BUILD, "HOPLITE_BUILD_ROOT is not set (tests/python/meson.build sets it)"
    stage = tmp_path / "stage"
    subprocess.run(["meson", "install", "-C", BUILD, "--no-rebuild", "--quiet", "--destdir",
                    str(stage)], check=True, capture_output=True)
    inits = glob.glob(str(stage / "**" / "hoplite" / "__init__.py"), recursive=True)
    assert len(inits) == 1, inits
    site = os.path.dirname(os.path.dirname(inits[0]))
    # where the interpreter looks: its platlib under the prefix, staged
    assert site.endswith(sysconfig.get_paths()["platlib"]) or "dist-packages" in site, site
    exts = glob.glob(os.path.join(site, "hoplite", "_hoplite*.so"))
    assert len(exts) == 1, exts
    # as a user's shell would: no LD_LIBRARY_PATH (meson test points it at the build tree)
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    env["PYTHONPATH"] = site
    ldd = subprocess.run(["ldd", exts[0]], capture_output=True, text=True, env=env).stdout
    lib = [ln for ln in ldd.splitlines() if "libhoplite.so.0" in ln]
    assert lib and str(stage) in lib[0], ldd
    code = ("import hoplite, sys; r = hoplite.load(sys.argv[1]).run(); "
            "print(hoplite.__file__); print(hoplite._hoplite.__file__); print(r.hash)")
    p = subprocess.run([sys.executable, "-c", code, STEP], env=env, cwd=tmp_path,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    init, ext, h = p.stdout.split()
    assert init == inits[0] and ext == exts[0]
    assert int(h) == hoplite.load(STEP).run().hash
