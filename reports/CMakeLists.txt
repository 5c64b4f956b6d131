# icarus_reports: the fit report (report.html, report.md, plots/*.svg) made from a fit
# folder alone. The charting library is Debian's libjs-dygraphs, inlined at build time.
find_file(ICARUS_DYGRAPHS_JS dygraph.min.js PATHS /usr/share/javascript/dygraphs NO_DEFAULT_PATH)
find_file(ICARUS_DYGRAPHS_CSS dygraph.min.css PATHS /usr/share/javascript/dygraphs NO_DEFAULT_PATH)
if(NOT ICARUS_DYGRAPHS_JS OR NOT ICARUS_DYGRAPHS_CSS)
  message(FATAL_ERROR "dygraphs not found in /usr/share/javascript/dygraphs: install the Debian package "
                      "libjs-dygraphs (scripts/install-deps.sh does)")
endif()
set(_assets
  "dygraphs_js=${ICARUS_DYGRAPHS_JS}"
  "dygraphs_css=${ICARUS_DYGRAPHS_CSS}"
  "report_js=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js"
  "report_css=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css")
set(_deps)
foreach(pair IN LISTS _assets)
  string(REGEX REPLACE "^[^=]+=" "" p "${pair}")
  list(APPEND _deps "${p}")
endforeach()
list(JOIN _assets "|" _assets_arg)  # one command-line argument; embed.cmake splits it
set(_out ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp)
add_custom_command(OUTPUT ${_out}
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${_assets_arg}" -DOUT=${_out} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${_deps} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Inlining dygraphs and the report's script and style"
  VERBATIM)
add_library(icarus_reports fit_folder.cpp svg.cpp report.cpp rerun.cpp ${_out})
target_include_directories(icarus_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(icarus_reports PUBLIC nlohmann_json::nlohmann_json fmt::fmt)
