# Configures, builds and runs a client project as a downstream user would. Standalone (BUILD_DIR): the module's
# build tree is installed into a scratch prefix and the client sees that prefix only. In ITK's modes (ITK_DIR):
# the client finds the ITK build tree that holds the module.
# Variables: CLIENT_SOURCE_DIR, CLIENT_PROGRAM, WORK_DIR, and BUILD_DIR or ITK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
if(ITK_DIR)
  set(find_args "-DITK_DIR=${ITK_DIR}")
else()
  set(prefix "${WORK_DIR}/install")
  execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" RESULT_VARIABLE rv)
  if(NOT rv EQUAL 0)
    message(FATAL_ERROR "cmake --install failed: ${rv}")
  endif()
  set(find_args "-DCMAKE_PREFIX_PATH=${prefix}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${CLIENT_SOURCE_DIR}" -B "${WORK_DIR}/build" ${find_args}
                        -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rv)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "configuring the client ${CLIENT_SOURCE_DIR} failed: ${rv}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rv)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "building the client ${CLIENT_SOURCE_DIR} failed: ${rv}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/${CLIENT_PROGRAM}" "${WORK_DIR}/cube.vtu" RESULT_VARIABLE rv)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "the client ${CLIENT_PROGRAM} failed: ${rv}")
endif()
