# pgdvio_report: the self-contained HTML report of a run (docs/report.md).
# Its front end (web/: three.js, uPlot and our own page code) is bundled by esbuild from the npm
# packages pinned in web/package-lock.json, and the bundle is compiled into the library, so an
# installed pgdvio writes reports with nothing from the network and no files beside it.
set(PGDVIO_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(PGDVIO_NODE_MODULES ${PGDVIO_WEB_DIR}/node_modules)
foreach(required three/package.json uplot/dist/uPlot.min.css esbuild/bin/esbuild)
  if(NOT EXISTS ${PGDVIO_NODE_MODULES}/${required})
    message(FATAL_ERROR "The report's front end is not installed (${PGDVIO_NODE_MODULES}/${required} is "
                        "missing): run scripts/setup, which runs `npm ci` in web/.")
  endif()
endforeach()

set(PGDVIO_WEB_SOURCES
  ${PGDVIO_WEB_DIR}/src/main.js
  ${PGDVIO_WEB_DIR}/src/view3d.js
  ${PGDVIO_WEB_DIR}/src/plots.js
  ${PGDVIO_WEB_DIR}/src/tables.js
)
set(PGDVIO_WEB_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/report_bundle.js)
add_custom_command(
  OUTPUT ${PGDVIO_WEB_BUNDLE}
  COMMAND ${PGDVIO_NODE_MODULES}/esbuild/bin/esbuild ${PGDVIO_WEB_DIR}/src/main.js --bundle --minify
          --format=iife --target=es2020 --legal-comments=none --log-level=warning
          --outfile=${PGDVIO_WEB_BUNDLE}
  DEPENDS ${PGDVIO_WEB_SOURCES} ${PGDVIO_WEB_DIR}/package-lock.json
  WORKING_DIRECTORY ${PGDVIO_WEB_DIR}
  COMMENT "Bundling the report's front end (esbuild)"
  VERBATIM)

set(PGDVIO_REPORT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
set(PGDVIO_REPORT_ASSET_FILES
  ${PGDVIO_WEB_DIR}/report.html
  ${PGDVIO_WEB_DIR}/report.css
  ${PGDVIO_NODE_MODULES}/uplot/dist/uPlot.min.css
  ${PGDVIO_WEB_BUNDLE})
add_custom_command(
  OUTPUT ${PGDVIO_REPORT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PGDVIO_REPORT_ASSETS_CPP}
          -DNAMES=kReportHtml|kReportCss|kUplotCss|kReportJs
          "-DFILES=${PGDVIO_WEB_DIR}/report.html|${PGDVIO_WEB_DIR}/report.css|${PGDVIO_NODE_MODULES}/uplot/dist/uPlot.min.css|${PGDVIO_WEB_BUNDLE}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${PGDVIO_REPORT_ASSET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report's front end"
  VERBATIM)

add_library(pgdvio_report
  frame_log.cpp
  decimate.cpp
  report_inputs.cpp
  report_data.cpp
  report_summary.cpp
  report_html.cpp
  ${PGDVIO_REPORT_ASSETS_CPP}
)
target_include_directories(pgdvio_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pgdvio_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgdvio_report
  PUBLIC pgdvio::core
  PRIVATE pgdvio::io pgdvio::eval fmt::fmt nlohmann_json::nlohmann_json pgdvio::warnings)
add_library(pgdvio::report ALIAS pgdvio_report)
