# libFuzzer harnesses (clang only): configure with CXX=clang++ -DICARUS_FUZZ=ON;
# scripts/fuzz.sh builds, seeds and runs them.
add_library(icarus_fuzz_harnesses harnesses.cpp)
target_link_libraries(icarus_fuzz_harnesses PUBLIC icarus_cli)
target_compile_definitions(icarus_fuzz_harnesses PRIVATE ICARUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(h config_file fit_spec record cli import_map fit_folder validated)
  add_executable(fuzz_${h} fuzz_main.cpp)
  target_compile_definitions(fuzz_${h} PRIVATE ICARUS_FUZZ_HARNESS=${h})
  target_link_libraries(fuzz_${h} PRIVATE icarus_fuzz_harnesses)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
