# MCAP logs (docs/mcap.md) read by npm @mcap/core: `eventfleet run --mcap` on a small scenario, the file
# validated record by record and compared with the --json document. Its npm packages come from
# web/node_modules, installed by ef_server's build. Included from tests/CMakeLists.txt.
if(TARGET ef_server AND EF_NODE)
  add_test(NAME io_mcap_read
           COMMAND ${EF_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/io/mcap_read_test.cjs $<TARGET_FILE:eventfleet>
                   ${PROJECT_SOURCE_DIR}/scenarios/paper-fig8.yaml)
  set_tests_properties(io_mcap_read PROPERTIES TIMEOUT 120)
endif()
