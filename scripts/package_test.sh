#!/usr/bin/env bash
# The installed CMake package (README.md, "Use asmc from your own CMake project"):
#   1. cmake --install build/release into a fresh prefix; nothing from tests, benchmarks or
#      fuzz targets is installed;
#   2. examples/own_plant, an outside project, is configured and built against that prefix
#      and run (it exits 0 only when its simulation tracks and the verifier certifies);
#   3. a consumer asking only COMPONENTS model configures without CGAL, GiNaC or FFTW being
#      searched (CMake trace), the same consumer asking for singularity does search CGAL
#      (the check can fail), and an unknown component fails the configure with a message;
#      a module linking a target without a recipe stops the build's configure;
#   4. the installed `asmc` runs and its `reproduce` defaults to the installed manifest.
# Usage: scripts/package_test.sh [BUILD_DIR]   (default build/release, already built)
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${1:-build/release}
[[ -d $build ]] || { echo "package_test: $build not built (scripts/test.sh)" >&2; exit 1; }
# Inside the build directory: under ccache's base_dir the paths are rewritten relative, so a
# second run compiles examples/own_plant from the cache.
work=$(mktemp -d "$src/$build/package_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "package_test: $*" >&2; exit 1; }
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
[[ -f $prefix/lib/cmake/asmc/asmcConfig.cmake && -x $prefix/bin/asmc ]] ||
  fail "asmcConfig.cmake or bin/asmc not installed"
if grep -E 'proofs_tests|asmc_test|catch|rapidcheck|bench|fuzz' "$build/install_manifest.txt"; then
  fail "test, benchmark or fuzz files installed (above)"
fi

# -O1 (the ci preset; users build -O2): the one file compiles in half the time.
cmake -S examples/own_plant -B "$work/own_plant" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" "${launcher[@]}" >"$work/own_plant.log" || { cat "$work/own_plant.log"; fail "own_plant configure"; }
cmake --build "$work/own_plant" >>"$work/own_plant.log" || { cat "$work/own_plant.log"; fail "own_plant build"; }
"$work/own_plant/own_plant" || fail "examples/own_plant did not both track and certify"

# A consumer of the components given in ASMC_COMPONENTS; the model-only one compiles and
# links a program using asmc::model alone.
mkdir -p "$work/consumer"
cat >"$work/consumer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(asmc REQUIRED COMPONENTS ${ASMC_COMPONENTS})
if(ASMC_COMPONENTS STREQUAL "model")
  add_executable(consumer main.cpp)
  target_link_libraries(consumer PRIVATE asmc::model)
endif()
CMAKE
cat >"$work/consumer/main.cpp" <<'CPP'
#include "asmc/model/affine_plant.hpp"
int main() {
  const asmc::LinearAffinePlant p(asmc::MatN<double>::Zero(1, 1), asmc::MatN<double>::Zero(1, 1),
                                  asmc::MatN<double>::Identity(1, 1));
  return p.dof() == 1 ? 0 : 1;
}
CPP
configure() {  # configure <name> <components>, traced; output in $work/<name>.log
  cmake -S "$work/consumer" -B "$work/consumer-$1" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
    "-DASMC_COMPONENTS=$2" "${launcher[@]}" --trace-expand --trace-redirect="$work/trace-$1" \
    >"$work/$1.log" 2>&1
}
searched='find_package\((CGAL|PkgConfig)|pkg_check_modules\((GINAC|FFTW3)'
configure model model || { cat "$work/model.log"; fail "model-only consumer configure"; }
if grep -E "$searched" "$work/trace-model"; then
  fail "COMPONENTS model searched CGAL, GiNaC or FFTW (trace above)"
fi
grep -q '^CGAL_DIR' "$work/consumer-model/CMakeCache.txt" && fail "COMPONENTS model set CGAL_DIR"
cmake --build "$work/consumer-model" >"$work/model-build.log" ||
  { cat "$work/model-build.log"; fail "model-only consumer build"; }
"$work/consumer-model/consumer" || fail "model-only consumer run"
configure singularity singularity ||
  { cat "$work/singularity.log"; fail "singularity consumer configure"; }
grep -qE 'find_package\(CGAL' "$work/trace-singularity" ||
  fail "COMPONENTS singularity did not search CGAL: the trace check above proves nothing"
if configure unknown "model;nosuch"; then
  fail "COMPONENTS nosuch configured"
fi
grep -q "unknown component 'nosuch'" "$work/unknown.log" ||
  { cat "$work/unknown.log"; fail "COMPONENTS nosuch: no clear message"; }

# A module linking an imported target without a recipe (cmake/asmcDependencies.cmake) stops
# the configure: no module can be installed without its dependencies.
mkdir -p "$work/norecipe/m/src"
cat >"$work/norecipe/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(asmc VERSION 0.1.0 LANGUAGES CXX)
list(APPEND CMAKE_MODULE_PATH "$src/cmake")
include(asmc_helpers)
include(asmc_package)
add_library(Unknown::Unknown INTERFACE IMPORTED)
asmc_add_module(m SOURCES m/src/m.cpp DEPENDS Unknown::Unknown)
CMAKE
echo 'int m() { return 0; }' >"$work/norecipe/m/src/m.cpp"
if cmake -S "$work/norecipe" -B "$work/norecipe-build" -G Ninja >"$work/norecipe.log" 2>&1; then
  fail "a module linking Unknown::Unknown configured"
fi
grep -q "module m links 'Unknown::Unknown'" "$work/norecipe.log" ||
  { cat "$work/norecipe.log"; fail "no recipe: no clear message"; }

"$prefix/bin/asmc" info >/dev/null || fail "installed asmc info"
"$prefix/bin/asmc" reproduce --help | grep -qF "$prefix/share/asmc/scenarios/chapter5/studies.toml" ||
  fail "installed asmc reproduce does not default to the installed manifest"
[[ -f $prefix/share/asmc/scenarios/chapter5/studies.toml ]] || fail "scenarios not installed"
echo "package_test: installed, examples/own_plant built and passed, components checked"
