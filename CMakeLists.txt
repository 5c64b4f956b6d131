cmake_minimum_required(VERSION 3.25)
project(icarus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ICARUS_WERROR "Treat warnings as errors" OFF)
option(ICARUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ICARUS_BUILD_TESTS "Build the test suite" ON)
option(ICARUS_BUILD_BENCH "Build the benchmarks" ON)
option(ICARUS_FUZZ "Build the libFuzzer harnesses (clang; implies ASan + UBSan)" OFF)
# A unity build compiles a target's sources in batches of 8 as one unit, so the heavy
# headers (Eigen, Ceres, CLI11, nlohmann, gtest) are parsed and their templates
# instantiated once per batch: half the compile time of a clean build (a CI build is
# one). Off for a developer's edit-compile loop, where a batch recompiles as one.
option(ICARUS_UNITY_BUILD "Compile each target in unity batches" ON)
# The Python module (python/, docs/python.md): its static libraries are position
# independent then (-fno-semantic-interposition keeps their calls direct, as in the PIE
# executables Debian's compiler makes anyway).
option(ICARUS_PYTHON "Build the Python module (pybind11, numpy)" ON)
if(ICARUS_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
set(CMAKE_UNITY_BUILD ${ICARUS_UNITY_BUILD})

add_compile_options(-Wall -Wextra)
# errno is never read: without it libm calls are pure, so sin/cos pairs fuse into sincos
# and repeated calls are shared (results are unchanged; IEEE semantics are kept).
add_compile_options(-fno-math-errno)
if(ICARUS_WERROR)
  add_compile_options(-Werror)
endif()
if(ICARUS_SANITIZE)
  # Not UBSan's alignment, object-size and null checks: they instrument every pointer
  # dereference and member access, a quarter of the stage's compile time (measured on the
  # command line's unity batch: 112 -> 85 s), for what is caught without them here: an
  # out-of-bounds access is ASan's (its redzones, on every object, not only those whose
  # size the compiler knows), a null dereference faults and ASan prints its stack, and
  # x86-64 loads unaligned data (an aligned SSE load of a misaligned Eigen type faults).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,object-size,null
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # the slowest statistical tests (20 fits each) skip themselves under the sanitizers
  add_compile_definitions(ICARUS_SANITIZED)
endif()
# Optimisation of the hot code (the model's right-hand sides, where a test run spends
# its time) when the build type's own level is lowered for compile time: the sanitizer
# build in CI compiles at -O1 (UBSan at -O2 doubles the compile time of the template-
# heavy fit, report and test code) and the model at this level (scripts/test.sh).
set(ICARUS_HOT_CODE_OPT "" CACHE STRING "Extra optimisation flags for icarus_core and icarus_sim (e.g. -O2)")

if(ICARUS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ICARUS_FUZZ needs clang++ (libFuzzer): CXX=clang++ cmake -DICARUS_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): quantiles, Brent, root bracketing
find_package(PkgConfig REQUIRED)
# `icarus sweep --mpi` (issue 32): optional; Debian's libopenmpi-dev (scripts/install-deps.sh)
option(ICARUS_MPI "Build the MPI mode of icarus sweep when MPI is found" ON)
set(ICARUS_HAVE_MPI OFF)
if(ICARUS_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(ICARUS_HAVE_MPI ON)
  endif()
endif()
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)  # SHA-256 of provenance (nettle-dev)

# The revision outputs name for provenance (fit.json, summary.json, validated cases):
# read at every build, not once at configure (a commit made after configuring was
# named by the one before it), "-dirty" when the tree has uncommitted changes.
set(ICARUS_GIT_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/icarus_git_revision.hpp)
add_custom_target(icarus_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${ICARUS_GIT_REVISION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${ICARUS_GIT_REVISION_HEADER}
  VERBATIM)

add_subdirectory(sim)
add_subdirectory(fit)
add_subdirectory(reports)
add_subdirectory(app)
if(ICARUS_PYTHON)
  # Debian's interpreter, the one its python3-numpy and python3-pytest serve (not one a
  # version manager put first on PATH)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

if(ICARUS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ICARUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ICARUS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
