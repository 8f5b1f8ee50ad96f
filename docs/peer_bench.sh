#!/usr/bin/env bash
# Equal-time peer benchmark against Mitsuba 3 on this machine (docs/peer_mitsuba.py):
#   bash docs/peer_bench.sh [SCENE] [-- extra args for peer_mitsuba.py, e.g. --seconds 20]
# Installs what it needs when missing: Mitsuba 3 and numpy in a virtual environment under
# target/peer-venv (pip), and Debian's libllvm19 for Mitsuba's LLVM variant (apt, as root).
set -euo pipefail
cd "$(dirname "$0")/.."
SCENE=${1:-scenes/cornell-box/cornell-box.gltf}
shift || true
[ "${1:-}" = "--" ] && shift
LLVM=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1
if [ ! -e "$LLVM" ]; then
    echo "peer: installing libllvm19 (Mitsuba's llvm_ad_rgb variant needs it)" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq libllvm19 >&2
fi
VENV=target/peer-venv
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import mitsuba, numpy" 2>/dev/null; then
    echo "peer: installing mitsuba and numpy into $VENV" >&2
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install -q "mitsuba==3.9.1" numpy >&2
fi
cargo build --release --quiet
export DRJIT_LIBLLVM_PATH=$LLVM WGPU_BACKEND=${WGPU_BACKEND:-vulkan} XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
exec "$VENV/bin/python" docs/peer_mitsuba.py "$SCENE" --duality target/release/duality "$@"
