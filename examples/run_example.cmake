# Runs one example for the test suite (cmake -DEXAMPLE=program -DEXPECT=regex -P run_example.cmake): it
# must exit 0 and print what it claims to (EXPECT). ctest's PASS_REGULAR_EXPRESSION alone ignores the exit code.
execute_process(COMMAND ${EXAMPLE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXAMPLE} exited with ${rc}")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "${EXAMPLE} did not print what it should (${EXPECT})")
endif()
