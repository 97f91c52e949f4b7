#!/usr/bin/env bash
# Longer fuzz campaigns than the replay tests (DESIGN.md sec. 7). Needs clang (scripts/setup).
#
#   fuzz/run_campaign.sh TARGET SECONDS [libFuzzer flag...]   run a campaign
#   fuzz/run_campaign.sh --merge TARGET                        keep what it found, minimized
#
# A campaign builds build-fuzz/ (clang, -DPENUMBRA_FUZZ=ON) if needed, seeds libFuzzer with the
# target's corpora (the folders its replay test reads, scene files converted to its input format by
# replay_TARGET --export), and runs fuzz_TARGET under nice for SECONDS. It leaves in fuzz-out/TARGET/:
#   corpus/       the grown corpus
#   artifacts/    crash-*, timeout-*, leak-*, oom-*: reproducers (replay one: build-fuzz/fuzz/fuzz_TARGET FILE)
#   campaign.log  libFuzzer's output, ending with its final statistics
# --merge adds to fuzz/corpus/TARGET/ the inputs of fuzz-out/TARGET/corpus that cover code edges the
# committed corpus and the seed folders do not (libFuzzer -merge=1), so the replay test keeps what
# was found; commit them (keep each corpus under ~200 files and 1 MB).
# Environment: PENUMBRA_FUZZ_BUILD (default build-fuzz), PENUMBRA_FUZZ_JOBS (build jobs, default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${PENUMBRA_FUZZ_BUILD:-build-fuzz}
jobs=${PENUMBRA_FUZZ_JOBS:-2}

usage() {
  sed -n '4,5p' "$0" >&2
  exit 2
}

build_target() {
  if [ ! -f "$build/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DPENUMBRA_FUZZ=ON -DPENUMBRA_BUILD_TESTS=OFF >/dev/null
  fi
  nice -n 10 cmake --build "$build" -j "$jobs" --target "fuzz_$1" "replay_$1" >/dev/null
}

export_seeds() {
  local target=$1 out=$2
  rm -rf "$out/seeds"
  mapfile -t corpora <"$build/fuzz/$target.corpora"
  "$build/fuzz/replay_$target" --export "$out/seeds" "${corpora[@]}" >/dev/null
}

if [ "${1:-}" = "--merge" ]; then
  [ $# -eq 2 ] || usage
  target=$2
  out=fuzz-out/$target
  build_target "$target"
  export_seeds "$target" "$out"
  # Merge into a scratch folder that already holds everything committed, then keep only the additions
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  mkdir -p "fuzz/corpus/$target"
  cp -r "fuzz/corpus/$target/." "$out/seeds/." "$scratch/"
  ls "$scratch" | sort >"$scratch.before"
  # Edge coverage only (-use_counters=0): hit counts would keep many near-duplicates
  nice -n 10 "$build/fuzz/fuzz_$target" -merge=1 -use_counters=0 "$scratch" "$out/corpus" >"$out/merge.log" 2>&1
  added=0
  while read -r f; do
    cp "$scratch/$f" "fuzz/corpus/$target/$f"
    added=$((added + 1))
  done < <(ls "$scratch" | sort | comm -13 "$scratch.before" -)
  rm -f "$scratch.before"
  echo "merge: added $added inputs to fuzz/corpus/$target ($(ls "fuzz/corpus/$target" | wc -l) files, $(du -sb "fuzz/corpus/$target" | cut -f1) bytes)"
  exit 0
fi

[ $# -ge 2 ] || usage
target=$1
seconds=$2
shift 2
[ -f "fuzz/fuzz_$target.cpp" ] || { echo "run_campaign: no target fuzz/fuzz_$target.cpp" >&2; exit 2; }
out=fuzz-out/$target
mkdir -p "$out/corpus" "$out/artifacts"
build_target "$target"
export_seeds "$target" "$out"
dict=()
[ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")

echo "campaign: fuzz_$target for $seconds s, log in $out/campaign.log" >&2
status=0
nice -n 10 "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 \
  -artifact_prefix="$out/artifacts/" "${dict[@]}" "$@" "$out/corpus" "$out/seeds" >"$out/campaign.log" 2>&1 || status=$?
grep -E '^stat::|^Done|ERROR|SUMMARY' "$out/campaign.log" >&2 || true
echo "campaign: exit $status; corpus $(ls "$out/corpus" | wc -l) inputs; artifacts: $(ls "$out/artifacts" | wc -l)" >&2
exit $status
