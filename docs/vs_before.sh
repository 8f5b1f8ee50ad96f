#!/usr/bin/env bash
# #9's measure: `duality bench` paths/s of this tree against the code before the issue (18acf5c),
# the two binaries alternated scene by scene on one machine in one sitting:
#   bash docs/vs_before.sh [OUT.tsv] [SIZE:SPP ...]      (default: 256:8, two rounds)
# ROUNDS=N sets the rounds; BEFORE=path/to/duality uses a binary already built at 18acf5c,
# otherwise it is built in target/before (a clone of this repository, ~6 min). The table:
#   python3 docs/vs_before_table.py OUT.tsv
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-target/vs_before.tsv}
shift || true
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(256:8)
ROUNDS=${ROUNDS:-2}
BASE=18acf5c
if [ -z "${BEFORE:-}" ]; then
    if [ ! -d target/before ]; then
        git clone -q . target/before
    fi
    git -C target/before checkout -q "$BASE"
    (cd target/before && cargo build --release --quiet)
    BEFORE=target/before/target/release/duality
fi
cargo build --release --quiet
AFTER=target/release/duality
export WGPU_BACKEND=${WGPU_BACKEND:-vulkan} XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
# One bench's paths/s per integrator, as "integrator<TAB>paths/s" lines (1.25 M → 1250000).
parse() {
    awk '/^integrator/ {i = $2} /^paths\/s/ {v = $2; u = $3; if (u == "M") v *= 1e6; else if (u == "k") v *= 1e3; print i "\t" v}'
}
echo -e "round\tsize\tscene\tbinary\tintegrator\tpaths_per_s" > "$OUT"
# The host beside the table (OUT.host): lavapipe compiles for the host's vector extensions, and
# the code before the issue ran 1.6x slower on an AVX2-only EPYC than on an AVX-512 one (session 33).
"$AFTER" bench scenes/cornell-box/cornell-box.gltf --width 8 --height 8 --spp 1 --integrators pt 2>&1 | grep -E '^(adapter|host) ' > "$OUT.host" || true
for r in $(seq 1 "$ROUNDS"); do
    for s in "${SIZES[@]}"; do
        w=${s%%:*}; spp=${s##*:}
        for scene in scenes/*/*.gltf; do
            name=$(basename "$scene" .gltf)
            # Alternate which binary runs first, round by round.
            if [ $((r % 2)) -eq 1 ]; then order="before after"; else order="after before"; fi
            for b in $order; do
                if [ "$b" = before ]; then
                    out=$("$BEFORE" bench "$scene" --width "$w" --height "$w" --spp "$spp" 2>&1)
                else
                    out=$("$AFTER" bench "$scene" --width "$w" --height "$w" --spp "$spp" --integrators pt,lt,bdpt 2>&1)
                fi
                echo "$out" | parse | while IFS=$'\t' read -r i v; do
                    echo -e "$r\t$w\t$name\t$b\t$i\t$v" >> "$OUT"
                done
            done
            echo "round $r, ${w}², $name done" >&2
        done
    done
done
echo "wrote $OUT" >&2
