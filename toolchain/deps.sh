#!/usr/bin/env bash
# Installs every Debian package the build and the tests need. Idempotent: when everything
# is present it only checks (well under a second). Works as root or through sudo.
#   toolchain/deps.sh          install what is missing
#   toolchain/deps.sh --check  list what is missing, exit 1 if anything is
set -euo pipefail

packages=(
  # host build
  cmake ninja-build g++ make ccache pkg-config
  # tests and benchmarks
  libgtest-dev googletest libbenchmark-dev
  # the signing code's cross-check against OpenSSL (host tests only)
  libssl-dev
  # the model and the simulator
  libeigen3-dev libode-dev
  # the host programs: argument parsing (CLI11) and JSON (nlohmann-json), header-only
  libcli11-dev nlohmann-json3-dev
  # stewartctl's Foxglove WebSocket server (Boost.Beast, header-only)
  libboost-dev
  # bare-metal Zynq (Cortex-A9, newlib)
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib binutils-arm-none-eabi
  # ARM Linux: myRIO (soft-float ABI) and the hard-float cross-architecture tests
  g++-arm-linux-gnueabi g++-arm-linux-gnueabihf libc6-armel-cross libc6-armhf-cross
  # fuzzing the decoders (libFuzzer comes with clang's runtime), and the house style of the
  # C++ (.clang-format, tools/check_format.sh)
  clang libclang-rt-14-dev clang-format
  # running ARM code on the host
  qemu-user qemu-system-arm
  # the Zynq's programmable logic (bsp/zynq/pl): RTL simulation and synthesis
  verilator yosys
  # make flash-zynq (JTAG) and make deploy-myrio (scp, ssh)
  openocd openssh-client
  # tools/plot_run.py (the paper-style figures of a simulation run), the campaigns' reports
  # and tools/frf.py (the frequency response, on numpy)
  python3 python3-matplotlib python3-numpy
  # the Python package (python/stewart): its native part on pybind11, its tests on pytest
  python3-dev pybind11-dev python3-pytest
  # and pip installing it (python/packaging): into a venv, with the build backend setuptools
  python3-pip python3-venv python3-setuptools python3-wheel
  # the campaigns' engines, tested for real: GNU parallel, and a one-node Slurm cluster
  # (slurmctld and slurmd, with munge for its authentication)
  parallel slurm-wlm munge
  # the independent readers and clients the host tools are tested against (tools/node);
  # npm comes as Debian's own package, or inside a nodejs from elsewhere (node_packages)
  nodejs
  # the browser HMI's tests: Debian's Chromium, driven by playwright-core (tools/node),
  # never a browser that a test tool downloads; fonts so that the screenshots have text
  chromium fonts-dejavu-core
  # the documentation site (docs/, mkdocs.yml): MkDocs and its Material theme
  mkdocs mkdocs-material
)

# The Node packages, exactly as each folder's package-lock.json pins them: the tests' readers
# and clients (tools/node) and the browser HMI's libraries, which stewartctl serves
# (station/hmi/web). Each is installed again only when its lock file changes.
node_packages() {
  local root dir
  root="$(cd "$(dirname "$0")/.." && pwd)"
  for dir in "$root/tools/node" "$root/station/hmi/web"; do
    if [[ -f $dir/node_modules/.package-lock.json ]] && cmp -s "$dir/package-lock.json" "$dir/node_modules/.stewart-lock"; then
      continue
    fi
    if ! command -v npm >/dev/null 2>&1; then
      echo "deps: installing npm"
      "${sudo[@]}" apt-get install -y -qq --no-install-recommends npm
    fi
    echo "deps: npm ci in ${dir#"$root"/}"
    npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error
    cp "$dir/package-lock.json" "$dir/node_modules/.stewart-lock"
  done
}

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  sudo=(false)  # nothing can be installed; said below when something is missing
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "deps: all ${#packages[@]} packages present"
  [[ ${1:-} == "--check" ]] || node_packages
  exit 0
fi
if [[ ${1:-} == "--check" ]]; then
  echo "deps: missing: ${missing[*]}"
  exit 1
fi

if [[ ${sudo[*]} == false ]]; then
  echo "deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
node_packages
echo "deps: done"
