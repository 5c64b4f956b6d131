add_library(icarus_io
  output.cpp
  fit_report.cpp
  revision.cpp
)
# the one file a new revision recompiles
set_source_files_properties(revision.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(icarus_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(icarus_io PUBLIC icarus_sim icarus_fit nlohmann_json::nlohmann_json fmt::fmt PRIVATE PkgConfig::NETTLE)
target_compile_definitions(icarus_io PRIVATE ICARUS_VERSION="${PROJECT_VERSION}")
# ICARUS_GIT_REVISION: the build's own (CMakeLists.txt, icarus_git_revision)
target_include_directories(icarus_io PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(icarus_io icarus_git_revision)

# the command line as a library: the icarus executable and the CLI fuzz harness
add_library(icarus_cli cli.cpp cmd_synth.cpp cmd_fit.cpp cmd_report.cpp cmd_import.cpp cmd_validated.cpp cmd_sweep.cpp sim_report.cpp sweep_charts.cpp mpi.cpp)
target_link_libraries(icarus_cli PUBLIC icarus_io icarus_reports CLI11::CLI11)
# `icarus sweep --mpi` (issue 32): OpenMPI when found (the sanitizer and fuzz builds leave it out)
if(ICARUS_HAVE_MPI)
  target_link_libraries(icarus_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(icarus_cli PRIVATE ICARUS_HAVE_MPI)
endif()

add_executable(icarus main.cpp)
target_link_libraries(icarus PRIVATE icarus_cli)
