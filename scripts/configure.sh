# Sourced by build.sh, sanitize.sh and fuzz.sh (not run): `configure <build-dir> [cmake arguments ...]` configures the
# checkout into <build-dir> with Ninja, through ccache when it is installed. CCACHE_BASEDIR is exported into the
# calling script, so the ninja it runs next compiles with paths relative to the checkout and clones share the cache.
# CC and CXX pick the compiler, as for CMake.
configure() {
  local build="$1"
  shift
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then
    export CCACHE_BASEDIR="$root"
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S "$root" -B "$build" -G Ninja "${launcher[@]}" "$@" >/dev/null
}
