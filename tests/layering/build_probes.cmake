# cmake -DBUILD_DIR=... -DPROBES="name|module|header|expected;..." -P build_probes.cmake
# Builds each probe target; a "refused" probe must fail to find its header, a "compiles" one must
# build. Prints one line per probe and fails on the first that does otherwise.
foreach(probe IN LISTS PROBES)
  string(REPLACE "|" ";" fields "${probe}")
  list(GET fields 0 target)
  list(GET fields 1 module)
  list(GET fields 2 header)
  list(GET fields 3 expected)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${target}
                  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(expected STREQUAL "refused")
    string(FIND "${output}" "${header}: No such file or directory" missing)
    if(status EQUAL 0 OR missing EQUAL -1)
      message(FATAL_ERROR "${module} including ${header}: expected the build to refuse it for want "
                          "of the header, got status ${status}:\n${output}")
    endif()
    message(STATUS "${module} cannot include ${header}: refused, as it must be")
  else()
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "${module} including ${header}: expected it to compile:\n${output}")
    endif()
    message(STATUS "${module} includes ${header}: compiles, as it must")
  endif()
endforeach()
