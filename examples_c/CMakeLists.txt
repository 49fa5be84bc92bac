# The C and C++ examples of libpsmodel, registered as CTest tests, plus the install
# rules for C users (header, libraries, psmodel.pc, CMake package config).
#
# After `cargo build --release` (or `cargo build --release -p psmodel-capi`) in the repository:
#   cmake -S examples_c -B build/c && cmake --build build/c && ctest --test-dir build/c
#   cmake --install build/c --prefix /some/prefix     # header, libs, .pc, CMake config
#
# Cache variables (all optional):
#   PSMODEL_ROOT         the repository (default: the parent of this directory)
#   PSMODEL_INCLUDE_DIR  where psmodel.h is (default: ${PSMODEL_ROOT}/include)
#   PSMODEL_LIBRARY_DIR  where libpsmodel.so/.a are (default: ${PSMODEL_ROOT}/target/release,
#                        or ${CARGO_TARGET_DIR}/release when that is set)
#   PSMODEL_MEMCHECK     also run every example under valgrind memcheck (default OFF)
#   PSMODEL_SANITIZE     also build every example with AddressSanitizer and
#                        UndefinedBehaviorSanitizer (-fsanitize=address,undefined, linked
#                        with the static library) as NAME_sanitize tests (default OFF)
cmake_minimum_required(VERSION 3.16)

get_filename_component(_psm_default_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
set(PSMODEL_ROOT "${_psm_default_root}" CACHE PATH "psmodel repository")
set(PSMODEL_INCLUDE_DIR "${PSMODEL_ROOT}/include" CACHE PATH "directory of psmodel.h")
if(DEFINED ENV{CARGO_TARGET_DIR} AND NOT "$ENV{CARGO_TARGET_DIR}" STREQUAL "")
  set(_psm_default_lib "$ENV{CARGO_TARGET_DIR}/release")
else()
  set(_psm_default_lib "${PSMODEL_ROOT}/target/release")
endif()
set(PSMODEL_LIBRARY_DIR "${_psm_default_lib}" CACHE PATH "directory of libpsmodel.so/.a")
option(PSMODEL_MEMCHECK "Also run every example under valgrind memcheck" OFF)
option(PSMODEL_SANITIZE "Also build and run every example with ASan and UBSan" OFF)

# The version comes from the header (which a Rust test keeps equal to Cargo.toml).
if(NOT EXISTS "${PSMODEL_INCLUDE_DIR}/psmodel.h")
  message(FATAL_ERROR "psmodel.h not found in PSMODEL_INCLUDE_DIR=${PSMODEL_INCLUDE_DIR}")
endif()
foreach(_part MAJOR MINOR PATCH)
  file(STRINGS "${PSMODEL_INCLUDE_DIR}/psmodel.h" _line
       REGEX "^#define PSM_VERSION_${_part} [0-9]+$")
  string(REGEX REPLACE "^#define PSM_VERSION_${_part} " "" _psm_${_part} "${_line}")
endforeach()

project(psmodel_c_examples
  VERSION ${_psm_MAJOR}.${_psm_MINOR}.${_psm_PATCH}
  DESCRIPTION "C and C++ examples of libpsmodel"
  LANGUAGES C CXX)
enable_testing()
include(GNUInstallDirs)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

set(PSMODEL_SHARED_NAME
    "${CMAKE_SHARED_LIBRARY_PREFIX}psmodel${CMAKE_SHARED_LIBRARY_SUFFIX}")
set(PSMODEL_STATIC_NAME
    "${CMAKE_STATIC_LIBRARY_PREFIX}psmodel${CMAKE_STATIC_LIBRARY_SUFFIX}")
set(PSMODEL_SHARED "${PSMODEL_LIBRARY_DIR}/${PSMODEL_SHARED_NAME}")
set(PSMODEL_STATIC "${PSMODEL_LIBRARY_DIR}/${PSMODEL_STATIC_NAME}")
foreach(_lib "${PSMODEL_SHARED}" "${PSMODEL_STATIC}")
  if(NOT EXISTS "${_lib}")
    message(FATAL_ERROR "${_lib} not found: run `cargo build --release` in ${PSMODEL_ROOT} "
                        "first, or set PSMODEL_LIBRARY_DIR")
  endif()
endforeach()
# What a Rust staticlib needs from the system (`--print native-static-libs`, less libc).
if(UNIX AND NOT APPLE)
  set(PSMODEL_STATIC_EXTRA "gcc_s;util;rt;m")
  set(PSMODEL_NATIVE_LIBS "-lgcc_s -lutil -lrt -lpthread -lm -ldl")
else()
  set(PSMODEL_STATIC_EXTRA "")
  set(PSMODEL_NATIVE_LIBS "")
endif()

# On ELF systems capi/build.rs gives libpsmodel.so the SONAME libpsmodel.so.<major> (same
# list of systems as capi/build.rs): programs linked with it record that name, not
# libpsmodel.so, and the loader looks for it. Cargo writes only libpsmodel.so, so the
# build tree gets a libpsmodel.so.<major> symlink to it in PSMODEL_RUNTIME_DIR (the
# examples' rpath), and the install is the usual libpsmodel.so.X.Y.Z with the symlinks
# libpsmodel.so.X and libpsmodel.so. Elsewhere the library is linked by name and found
# as libpsmodel.<ext> in PSMODEL_LIBRARY_DIR.
if(CMAKE_SYSTEM_NAME MATCHES "^(Linux|Android|FreeBSD|DragonFly|NetBSD|OpenBSD)$")
  set(PSMODEL_SONAME "${PSMODEL_SHARED_NAME}.${PROJECT_VERSION_MAJOR}")
  set(PSMODEL_SHARED_INSTALLED_NAME "${PSMODEL_SHARED_NAME}.${PROJECT_VERSION}")
  set(PSMODEL_SONAME_PROPERTY "IMPORTED_SONAME \"${PSMODEL_SONAME}\"")
  set(PSMODEL_RUNTIME_DIR "${CMAKE_CURRENT_BINARY_DIR}/psmodel-runtime")
  file(MAKE_DIRECTORY "${PSMODEL_RUNTIME_DIR}")
  file(CREATE_LINK "${PSMODEL_SHARED}" "${PSMODEL_RUNTIME_DIR}/${PSMODEL_SONAME}" SYMBOLIC)
else()
  set(PSMODEL_SONAME "")
  set(PSMODEL_SHARED_INSTALLED_NAME "${PSMODEL_SHARED_NAME}")
  set(PSMODEL_SONAME_PROPERTY "IMPORTED_NO_SONAME TRUE")
  set(PSMODEL_RUNTIME_DIR "${PSMODEL_LIBRARY_DIR}")
endif()

# The library as a user links it: shared and static.
add_library(psmodel::shared SHARED IMPORTED)
set_target_properties(psmodel::shared PROPERTIES
  IMPORTED_LOCATION "${PSMODEL_SHARED}"
  INTERFACE_INCLUDE_DIRECTORIES "${PSMODEL_INCLUDE_DIR}")
if(PSMODEL_SONAME)
  set_target_properties(psmodel::shared PROPERTIES IMPORTED_SONAME "${PSMODEL_SONAME}")
else()
  set_target_properties(psmodel::shared PROPERTIES IMPORTED_NO_SONAME TRUE)
endif()
add_library(psmodel::static STATIC IMPORTED)
set_target_properties(psmodel::static PROPERTIES
  IMPORTED_LOCATION "${PSMODEL_STATIC}"
  INTERFACE_INCLUDE_DIRECTORIES "${PSMODEL_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};${PSMODEL_STATIC_EXTRA}")

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(PSMODEL_WARNINGS -Wall -Wextra -pedantic -Werror)
else()
  set(PSMODEL_WARNINGS "")
endif()

find_program(PSMODEL_VALGRIND valgrind)
if(PSMODEL_MEMCHECK AND NOT PSMODEL_VALGRIND)
  message(FATAL_ERROR "PSMODEL_MEMCHECK=ON but valgrind was not found")
endif()

if(PSMODEL_SANITIZE AND NOT CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  message(FATAL_ERROR "PSMODEL_SANITIZE=ON needs GCC or Clang")
endif()
# Any report ends the program with an error; leaks are reported (LeakSanitizer).
set(PSMODEL_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
set(PSMODEL_SANITIZE_ENV
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")

# psm_example(NAME SOURCE [ARGS...]): NAME_shared and NAME_static executables, each a
# test (and a valgrind test with PSMODEL_MEMCHECK) run with ARGS; with PSMODEL_SANITIZE
# also NAME_sanitize (the C code instrumented; the Rust library's memory is checked
# through ASan's malloc and bounds of what C hands it).
function(psm_example name source)
  if(PSMODEL_SANITIZE)
    set(_target ${name}_sanitize)
    add_executable(${_target} ${source})
    target_link_libraries(${_target} PRIVATE psmodel::static Threads::Threads)
    if(UNIX AND NOT APPLE)
      target_link_libraries(${_target} PRIVATE m)
    endif()
    target_compile_options(${_target} PRIVATE ${PSMODEL_WARNINGS} ${PSMODEL_SANITIZE_FLAGS})
    target_link_options(${_target} PRIVATE ${PSMODEL_SANITIZE_FLAGS})
    set_target_properties(${_target} PROPERTIES
      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
      CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    add_test(NAME ${_target} COMMAND ${_target} ${ARGN})
    set_tests_properties(${_target} PROPERTIES ENVIRONMENT "${PSMODEL_SANITIZE_ENV}")
  endif()
  foreach(_link shared static)
    set(_target ${name}_${_link})
    add_executable(${_target} ${source})
    target_link_libraries(${_target} PRIVATE psmodel::${_link} Threads::Threads)
    if(UNIX AND NOT APPLE)
      target_link_libraries(${_target} PRIVATE m)
    endif()
    target_compile_options(${_target} PRIVATE ${PSMODEL_WARNINGS})
    set_target_properties(${_target} PROPERTIES
      C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
      CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
      BUILD_RPATH "${PSMODEL_RUNTIME_DIR}")
    add_test(NAME ${_target} COMMAND ${_target} ${ARGN})
    if(PSMODEL_MEMCHECK)
      add_test(NAME ${_target}_memcheck
               COMMAND ${PSMODEL_VALGRIND} --tool=memcheck --error-exitcode=99
                       --leak-check=full --show-leak-kinds=definite,indirect
                       --errors-for-leak-kinds=definite,indirect --track-origins=yes
                       --quiet $<TARGET_FILE:${_target}> ${ARGN})
    endif()
  endforeach()
endfunction()

psm_example(point point.c)
psm_example(batch batch.c)
psm_example(limits limits.c)
psm_example(errors errors.c "${CMAKE_CURRENT_SOURCE_DIR}/data")
psm_example(cpp_example cpp_example.cpp)
psm_example(aliases aliases.c)
# The benchmark runs as a smoke test only (a few points, no timing checked); run it by
# hand for the figures: build/c/benchmark_shared 2000000 5
psm_example(benchmark benchmark.c 2000 1)
# The same for psm_batch_evaluate_parallel (scaling with the cores; benches/README.md):
# build/c/parallel_benchmark_shared 10000000 9
psm_example(parallel_benchmark parallel_benchmark.c 10000 1)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/flight.c")
  psm_example(flight flight.c "${PSMODEL_ROOT}/data/sample_flight.csv")
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fleet.c")
  psm_example(fleet fleet.c "${PSMODEL_ROOT}/tests/data/fleet_sample.csv")
endif()

# ELF: libpsmodel.so has the SONAME libpsmodel.so.<major>, and a program linked with it
# records that name (not a path, not libpsmodel.so) and runs through the symlink in
# PSMODEL_RUNTIME_DIR (point_shared above).
if(PSMODEL_SONAME)
  if(CMAKE_READELF)
    set(PSMODEL_DUMP "${CMAKE_READELF}")
  elseif(CMAKE_OBJDUMP)
    set(PSMODEL_DUMP "${CMAKE_OBJDUMP}")
  else()
    find_program(PSMODEL_DUMP NAMES readelf llvm-readelf objdump llvm-objdump)
  endif()
  if(PSMODEL_DUMP)
    add_test(NAME soname
             COMMAND ${CMAKE_COMMAND} -DDUMP=${PSMODEL_DUMP} -DLIBRARY=${PSMODEL_SHARED}
                     -DSONAME=${PSMODEL_SONAME} -DPROGRAM=$<TARGET_FILE:point_shared>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_soname.cmake)
  else()
    message(STATUS "neither readelf nor objdump found: the SONAME test is left out")
  endif()
endif()

# The header alone, warning-free in each standard (-fsyntax-only: nothing is linked).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  foreach(_std c99 c11)
    add_test(NAME header_${_std}
             COMMAND ${CMAKE_C_COMPILER} -std=${_std} ${PSMODEL_WARNINGS} -fsyntax-only
                     -I${PSMODEL_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/header_check.c)
  endforeach()
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  foreach(_std c++11 c++17)
    add_test(NAME header_${_std}
             COMMAND ${CMAKE_CXX_COMPILER} -std=${_std} ${PSMODEL_WARNINGS} -fsyntax-only
                     -I${PSMODEL_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/header_check.cpp)
  endforeach()
endif()

# The FMU's own C test (fmu/tests/c), when its directory is there.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../fmu/tests/c/CMakeLists.txt")
  add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../fmu/tests/c" fmu)
endif()

# Installation for C users: cmake --install <build> --prefix <prefix>.
include(CMakePackageConfigHelpers)
install(FILES "${PSMODEL_INCLUDE_DIR}/psmodel.h" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PSMODEL_STATIC}" DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(PSMODEL_SONAME)
  # libpsmodel.so.X.Y.Z, and libpsmodel.so.X -> it, libpsmodel.so -> libpsmodel.so.X
  # (relative symlinks made here, installed as symlinks).
  install(PROGRAMS "${PSMODEL_SHARED}" DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RENAME "${PSMODEL_SHARED_INSTALLED_NAME}")
  set(_psm_links "${CMAKE_CURRENT_BINARY_DIR}/psmodel-install-links")
  file(MAKE_DIRECTORY "${_psm_links}")
  file(CREATE_LINK "${PSMODEL_SHARED_INSTALLED_NAME}" "${_psm_links}/${PSMODEL_SONAME}"
       SYMBOLIC)
  file(CREATE_LINK "${PSMODEL_SONAME}" "${_psm_links}/${PSMODEL_SHARED_NAME}" SYMBOLIC)
  install(FILES "${_psm_links}/${PSMODEL_SONAME}" "${_psm_links}/${PSMODEL_SHARED_NAME}"
          DESTINATION ${CMAKE_INSTALL_LIBDIR})
else()
  install(FILES "${PSMODEL_SHARED}" DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
# The .pc finds its prefix relative to itself, so `cmake --install --prefix P` works.
file(RELATIVE_PATH PSMODEL_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(psmodel.pc.in "${CMAKE_CURRENT_BINARY_DIR}/psmodel.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/psmodel.pc"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
configure_package_config_file(psmodelConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/psmodelConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/psmodel
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
# 0.x: minor versions may break the API, so only the same minor version is compatible.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/psmodelConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/psmodelConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/psmodelConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/psmodel)
