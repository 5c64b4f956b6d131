add_executable(icarus_bench bench_sim.cpp)
target_link_libraries(icarus_bench PRIVATE icarus_sim icarus_io benchmark::benchmark)
target_compile_definitions(icarus_bench PRIVATE ICARUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(icarus_fit_bench bench_fit.cpp)
target_link_libraries(icarus_fit_bench PRIVATE icarus_fit benchmark::benchmark)
target_compile_definitions(icarus_fit_bench PRIVATE ICARUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(icarus_report_bench bench_report.cpp)
target_link_libraries(icarus_report_bench PRIVATE icarus_reports benchmark::benchmark)
