# SPDX-License-Identifier: MIT
# Sourced by the whole-run scripts: the repository root as working directory, the built
# rollsim (or $ROLLSIM), and the presets from the arguments or the script's defaults.
# Usage: bench_setup OUT_DIR DEFAULT_PRESET... -- "$@"   sets rollsim, out and presets.
bench_setup() {
  cd "$(dirname "${BASH_SOURCE[0]}")/.."
  rollsim=${ROLLSIM:-build/bin/rollsim}
  [ -x "$rollsim" ] || { echo "build first: cmake --build build" >&2; exit 2; }
  out=$1
  shift
  local defaults=()
  while [ "$1" != "--" ]; do defaults+=("$1"); shift; done
  shift
  presets=("$@")
  [ ${#presets[@]} -gt 0 ] || presets=("${defaults[@]}")
  mkdir -p "$out"
}
