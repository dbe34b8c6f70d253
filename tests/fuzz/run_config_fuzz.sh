#!/usr/bin/env bash
# Builds tests/fuzz/config_fuzz.cpp with clang's libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer (only the sources the configuration parser needs, -O1 -DNDEBUG as a
# release build sees toml++) and runs it for SECONDS from the built-in job's TOML as the seed.
#   bash tests/fuzz/run_config_fuzz.sh [SECONDS=60] [WORK_DIR=build/fuzz]
# Needs clang and libclang-rt-dev (Debian: clang, libclang-rt-14-dev) and a configured build
# directory build/release (for gustmc/version.hpp and the gustmc binary that prints the seed).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
work=${2:-build/fuzz}
release=${GUSTMC_BUILD_DIR:-build/release}
mkdir -p "$work/obj" "$work/corpus"
inc=(-Iengine/app/include -Iengine/app/src -I"$release/engine/app/include" -Iengine/model/include
     -Iengine/generate/include -Iengine/analysis/include -Iengine/io/include -I/usr/include/eigen3)
srcs=(engine/app/src/run_config.cpp engine/app/src/config_keys.cpp engine/model/src/component.cpp
      engine/model/src/error.cpp engine/model/src/mil_spec.cpp
      engine/model/src/equal_power_segmentation.cpp engine/model/src/spectrum.cpp
      engine/model/src/linear_response.cpp engine/model/src/state_space.cpp
      engine/generate/src/method.cpp engine/analysis/src/discrete_gust.cpp
      engine/analysis/src/rigid_aircraft.cpp tests/fuzz/config_fuzz.cpp)
flags=(-std=c++20 -O1 -g -DNDEBUG -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined)
jobs=0
for src in "${srcs[@]}"; do
  obj="$work/obj/$(basename "$src" .cpp).o"
  [ "$obj" -nt "$src" ] && continue
  clang++ "${flags[@]}" "${inc[@]}" -c "$src" -o "$obj" &
  if (( ++jobs >= $(nproc) )); then wait -n; jobs=$((jobs - 1)); fi
done
wait
clang++ -fsanitize=fuzzer,address,undefined "$work"/obj/*.o -o "$work/config_fuzz"
[ -s "$work/corpus/default.toml" ] || "$release/gustmc" --print-default >"$work/corpus/default.toml"
cd "$work"
exec ./config_fuzz -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 corpus
