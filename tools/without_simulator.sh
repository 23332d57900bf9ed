#!/usr/bin/env bash
# Runs a command on this machine as if the simulator's packages (ODE, Verilator, QEMU) were
# not installed: in a private mount namespace, their headers, libraries, CMake and
# pkg-config files and programs are hidden. make test builds the operator-only preset
# (station) this way, so that a lab PC without them is what is proven, not assumed.
#
#   tools/without_simulator.sh cmake --build --preset station
#
# Hiding needs root and mount namespaces; where either is missing the command runs with the
# packages visible, and the script says so on stderr.
set -euo pipefail

if [[ "${1:-}" != "--hidden" ]]; then
  if [[ $(id -u) -ne 0 ]] || ! unshare --mount --propagation private true 2>/dev/null; then
    echo "without_simulator: cannot hide ODE, Verilator and QEMU here (needs root and mount" \
      "namespaces): running with them visible" >&2
    exec "$@"
  fi
  exec unshare --mount --propagation private bash "$0" --hidden "$@"
fi
shift

# Folders become empty; files become /dev/null, which neither a compiler, a linker nor
# pkg-config can use and which cannot be executed.
shopt -s nullglob
for d in /usr/include/ode /usr/share/verilator /usr/share/qemu /usr/lib/*/cmake/ode*; do
  [[ -d "$d" ]] && mount -t tmpfs none "$d"
done
for f in /usr/lib/*/libode.* /usr/lib/*/pkgconfig/ode.pc /usr/bin/verilator* /usr/bin/qemu-arm \
  /usr/bin/qemu-system-arm /usr/bin/ode-config; do
  [[ -f "$f" ]] && mount --bind /dev/null "$f"
done

# What the hiding must achieve, checked before the command runs.
still=()
[[ -e /usr/include/ode/ode.h ]] && still+=(ODE)
verilator --version > /dev/null 2>&1 && still+=(Verilator)
qemu-system-arm --version > /dev/null 2>&1 && still+=(QEMU)
if ((${#still[@]} > 0)); then
  echo "without_simulator: ${still[*]} still usable after hiding; refusing to run" >&2
  exit 1
fi
exec "$@"
