#!/usr/bin/env bash
# Configures a build folder with Ninja: usage (sourced) configure DIR [cmake args ...].
# Ninja compiles a library's dependants while the library is still linking, which
# the Makefile generator does not (a third off the two-core sanitizer build). A folder
# configured earlier with another generator is reconfigured from scratch (CMake
# refuses to switch generators in place).
configure() {
  local dir=$1
  shift
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
    echo "configure: $dir was made by another CMake generator: reconfiguring it with Ninja"
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  cmake -S . -B "$dir" -G Ninja "$@"
}
