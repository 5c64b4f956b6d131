include(GoogleTest)
add_executable(icarus_tests
  test_frames.cpp
  test_table.cpp
  test_atmosphere.cpp
  test_ode.cpp
  test_hybrid.cpp
  test_components.cpp
  test_deployment.cpp
  test_units.cpp
  test_output.cpp
  test_ejection_seat.cpp
  test_drogue_extraction.cpp
  test_seat_parts.cpp
  test_physics_laws.cpp
  test_synth_noise.cpp
  test_rigid_body.cpp
  test_carrier.cpp
  test_seat_sim.cpp
  test_forces.cpp
  test_dri.cpp
  test_parachute.cpp
  test_recovery.cpp
  test_sequence.cpp
  test_config.cpp
  test_cli.cpp
  test_record.cpp
  test_fit.cpp
  test_safety.cpp
  test_bad_input.cpp
  test_fuzz_regressions.cpp
  test_adequacy.cpp
  test_report.cpp
  test_import.cpp
  test_validated.cpp
  test_qualification.cpp
  test_body_rates.cpp
  test_sweep.cpp
  test_population.cpp
  fuzz/harnesses.cpp
)
target_link_libraries(icarus_tests PRIVATE icarus_cli GTest::gtest_main)
# the harnesses are also the fuzz targets' library: kept a unit of their own
set_source_files_properties(fuzz/harnesses.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_compile_definitions(icarus_tests PRIVATE
  ICARUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ICARUS_BINARY="$<TARGET_FILE:icarus>")
add_dependencies(icarus_tests icarus)
if(ICARUS_HAVE_MPI)  # the binary has `icarus sweep --mpi`: run it under mpirun (MPIEXEC_EXECUTABLE)
  target_compile_definitions(icarus_tests PRIVATE ICARUS_HAVE_MPI ICARUS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# the report tests read one fit folder, made once per ctest run by a fixture
gtest_discover_tests(icarus_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-Report.*")
gtest_discover_tests(icarus_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "Report.*"
  PROPERTIES FIXTURES_REQUIRED report_fit ENVIRONMENT "ICARUS_REPORT_FIXTURE=${CMAKE_BINARY_DIR}/report-fixture")
add_test(NAME ReportFixture.Fit
  COMMAND icarus fit ${CMAKE_CURRENT_SOURCE_DIR}/report_fixture.yaml --threads 2 -q -o ${CMAKE_BINARY_DIR}/report-fixture)
set_tests_properties(ReportFixture.Fit PROPERTIES FIXTURES_SETUP report_fit)

# the Python module (docs/python.md), by pytest with Debian's interpreter
if(ICARUS_PYTHON)
  add_test(NAME Python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ICARUS_SOURCE_DIR=${PROJECT_SOURCE_DIR};ICARUS_BINARY=$<TARGET_FILE:icarus>")
endif()
