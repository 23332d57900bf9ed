#!/bin/sh
# pip installs the build's package folder (PKG) as a Python user does, into a fresh venv
# (VENV, with Debian's numpy seen through --system-site-packages), offline with Debian's
# setuptools, then uses it from another folder with no PYTHONPATH: the link's tables, the
# stepped simulation, and the twin's simulator found from the installed package.
#   sh python/tests/pip_install.sh PKG VENV
set -eu
pkg=$1
venv=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A copy: pip builds in the folder it is given, and the build's own stays as it is.
cp -r "$pkg" "$work/pkg"
rm -rf "$venv"
/usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install --quiet --no-build-isolation --no-index "$work/pkg"
cd "$work"
env -u PYTHONPATH -u STEWART_SIM VENV="$venv" "$venv/bin/python" - <<'PY'
import os
import stewart
import stewart.sim
where = os.path.dirname(os.path.abspath(stewart.__file__))
assert where.startswith(os.path.abspath(os.environ["VENV"])), where
assert stewart.CONTROLLERS[0] == "fl-lqr"
s = stewart.sim.Sim(seed=1)
s.boot()
s.command("arm")
s.advance(200)
assert abs(s.estimate()[2] - s.true_pose()[2]) < 0.005
assert os.access(stewart._stewart_sim(), os.X_OK), "the twin's simulator, from the installed package"
print("installed in", where, "and working")
PY
"$venv/bin/python" -m pip show stewart | sed -n 1,2p
