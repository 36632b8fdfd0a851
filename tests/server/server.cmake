# The ground station's tests (issue 6): API tests in C++ against the real server on loopback, the
# Foxglove client test and the browser test in node. Included from tests/CMakeLists.txt.
ef_test(server ef_server)
if(TARGET test_server)
  # Both node tests start the real `eventfleet serve` on a free loopback port; their npm packages come
  # from web/node_modules, installed by ef_server's build.
  add_test(NAME server_foxglove
           COMMAND ${EF_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/foxglove_client_test.cjs $<TARGET_FILE:eventfleet>
                   ${CMAKE_CURRENT_SOURCE_DIR}/server/scenarios/field.yaml)
  set_tests_properties(server_foxglove PROPERTIES TIMEOUT 120)
  # The page's code for the coded live feed (web/src/live.ts) against the real server.
  add_test(NAME server_page_feed
           COMMAND ${EF_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/page_feed_client_test.cjs $<TARGET_FILE:eventfleet>
                   ${CMAKE_CURRENT_SOURCE_DIR}/server/scenarios/field.yaml)
  set_tests_properties(server_page_feed PROPERTIES TIMEOUT 120)
  # Chromium under the sanitized build would only test chromium's patience: Release only.
  if(NOT EVENTFLEET_SANITIZE)
    add_test(NAME server_browser
             COMMAND ${EF_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/server/browser_test.cjs $<TARGET_FILE:eventfleet>
                     ${CMAKE_CURRENT_SOURCE_DIR}/server/scenarios/field.yaml ${CMAKE_CURRENT_BINARY_DIR}/server/screenshot.png)
    set_tests_properties(server_browser PROPERTIES TIMEOUT 180)
  endif()
endif()
