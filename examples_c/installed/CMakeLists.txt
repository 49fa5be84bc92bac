# A C user's project built against an installed libpsmodel, the way a user would:
#   cmake -S examples_c/installed -B build/installed -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build/installed && ctest --test-dir build/installed
# It builds examples_c/point.c twice, against psmodel::psmodel (shared) and
# psmodel::psmodel_static, and runs both. scripts/test-c.sh does this after
# `cmake --install`.
cmake_minimum_required(VERSION 3.16)
project(psmodel_installed_example LANGUAGES C)
enable_testing()

find_package(psmodel 0.3 REQUIRED CONFIG)
message(STATUS "psmodel ${psmodel_VERSION} from ${psmodel_DIR}")

get_filename_component(_examples "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
foreach(_link psmodel psmodel_static)
  add_executable(point_${_link} "${_examples}/point.c")
  target_link_libraries(point_${_link} PRIVATE psmodel::${_link})
  if(UNIX AND NOT APPLE)
    target_link_libraries(point_${_link} PRIVATE m)
  endif()
  set_target_properties(point_${_link} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                  BUILD_RPATH "${psmodel_LIBRARY_DIR}")
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(point_${_link} PRIVATE -Wall -Wextra -pedantic -Werror)
  endif()
  add_test(NAME point_${_link} COMMAND point_${_link})
endforeach()
