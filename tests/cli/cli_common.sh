# SPDX-License-Identifier: MIT
# Shared start of the command-line checks, sourced as: source cli_common.sh NAME "$@"
# It checks the two arguments (ROLLSIM_BINARY SCRATCH_DIRECTORY), sets `rollsim` and `dir`,
# creates the directory and defines fail MESSAGE.
cli_name=$1
shift
if [ $# -ne 2 ]; then
  echo "usage: $0 ROLLSIM_BINARY SCRATCH_DIRECTORY" >&2
  exit 2
fi
rollsim=$1
dir=$2

fail() {
  echo "$cli_name cli: FAIL: $*" >&2
  exit 1
}

mkdir -p "$dir"
