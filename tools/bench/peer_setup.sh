# Shared by the tools/bench/*_vs_torch.sh scripts (sourced, not run): the two programs to compare
# and the checks that both can run.
#   SMPLSYNTH   the smplsynth binary (default build/release/smplsynth)
#   PYTHON      interpreter with Debian's torch (default /usr/bin/python3)
# Sets: here (this folder), smplsynth, python, torch_env (the prefix to run the peer with).

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
smplsynth="${SMPLSYNTH:-build/release/smplsynth}"
python="${PYTHON:-/usr/bin/python3}"

if [[ ! -x "$smplsynth" ]]; then
    echo "$0: error: smplsynth binary not found or not executable: $smplsynth" >&2
    echo "  build it first (release build), or point SMPLSYNTH at it" >&2
    exit 1
fi
if ! "$python" -c 'import torch' 2>/dev/null; then
    echo "$0: error: $python cannot import torch (apt-get install python3-torch)" >&2
    exit 1
fi

# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE may be set on this machine so that old OpenBLAS
# builds stay correct; they slow a current OpenBLAS down, so the torch side runs with both
# unset, to measure the peer at its best. (They are left alone everywhere else.)
torch_env=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE)
