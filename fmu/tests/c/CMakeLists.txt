# C test of the FMU binary: dlopens binaries/linux64/PollSchumann.so of the unpacked
# PollSchumann.fmu and drives the FMI 2.0 state machine (fmu_state_machine.c).
#
# Use from a parent project with add_subdirectory(fmu), or on its own:
#   cmake -S fmu/tests/c -B build/fmu && cmake --build build/fmu && ctest --test-dir build/fmu
#
# Cache variables:
#   PSMODEL_FMU          a built PollSchumann.fmu; empty (default): build it at build time
#                        with `cargo run --release -p psmodel-fmu --bin build-fmu`
#   PSMODEL_FMU_VALGRIND also run the test under valgrind when it is found (default ON)
cmake_minimum_required(VERSION 3.18)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(psmodel_fmu_c_test C)
  enable_testing()
endif()

set(PSMODEL_FMU "" CACHE FILEPATH
    "PollSchumann.fmu to test (empty: build it with cargo at build time)")
option(PSMODEL_FMU_VALGRIND "Also run the FMU C test under valgrind if found" ON)

get_filename_component(_psm_fmu_repo "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(_psm_fmu_dir "${CMAKE_CURRENT_BINARY_DIR}/PollSchumann")

add_executable(fmu_state_machine fmu_state_machine.c)
set_target_properties(fmu_state_machine PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
target_compile_options(fmu_state_machine PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(fmu_state_machine PRIVATE ${CMAKE_DL_LIBS} m)

# Unpack the FMU at build time (always re-run: cargo and the unpack are cheap when
# nothing changed, and CMake cannot see the Rust sources).
if(PSMODEL_FMU)
  set(_psm_fmu_file "${PSMODEL_FMU}")
  set(_psm_fmu_build_cmd "")
else()
  find_program(PSMODEL_CARGO cargo REQUIRED)
  set(_psm_fmu_file "${CMAKE_CURRENT_BINARY_DIR}/PollSchumann.fmu")
  set(_psm_fmu_build_cmd
      COMMAND ${PSMODEL_CARGO} run --release --quiet -p psmodel-fmu --bin build-fmu --
              -o ${_psm_fmu_file})
endif()
add_custom_target(psmodel_fmu_unpacked ALL
  ${_psm_fmu_build_cmd}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_psm_fmu_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_psm_fmu_dir}
  COMMAND ${CMAKE_COMMAND} -E chdir ${_psm_fmu_dir} ${CMAKE_COMMAND} -E tar xf ${_psm_fmu_file}
  WORKING_DIRECTORY ${_psm_fmu_repo}
  COMMENT "Unpacking PollSchumann.fmu into ${_psm_fmu_dir}"
  VERBATIM)
add_dependencies(fmu_state_machine psmodel_fmu_unpacked)

add_test(NAME fmu_state_machine COMMAND fmu_state_machine ${_psm_fmu_dir})

# Not a test: the step benchmark (fmu/README.md, "Performance").
add_executable(fmu_step_benchmark fmu_step_benchmark.c)
set_target_properties(fmu_step_benchmark PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                    C_EXTENSIONS OFF)
target_compile_options(fmu_step_benchmark PRIVATE -O2 -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(fmu_step_benchmark PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(fmu_step_benchmark psmodel_fmu_unpacked)

find_program(PSMODEL_VALGRIND valgrind)
if(PSMODEL_FMU_VALGRIND AND PSMODEL_VALGRIND)
  add_test(NAME fmu_state_machine_valgrind
           COMMAND ${PSMODEL_VALGRIND} --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite,indirect --quiet
                   $<TARGET_FILE:fmu_state_machine> ${_psm_fmu_dir} 100)
endif()

# The FMU binary has no SONAME. libpsmodel.so gets one (libpsmodel.so.<major>) from the
# root build.rs, which uses cargo:rustc-link-arg because Cargo passes a dependency's
# rustc-cdylib-link-arg on to dependent cdylibs (rust-lang/cargo#9562): PollSchumann.so
# would then call itself libpsmodel.so.0, and a process that loaded it would take it for
# libpsmodel.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  if(CMAKE_READELF)
    set(PSMODEL_FMU_DUMP "${CMAKE_READELF}")
  else()
    find_program(PSMODEL_FMU_DUMP NAMES readelf llvm-readelf objdump llvm-objdump)
  endif()
  if(PSMODEL_FMU_DUMP)
    add_test(NAME fmu_no_soname
             COMMAND ${CMAKE_COMMAND} -DDUMP=${PSMODEL_FMU_DUMP}
                     -DLIBRARY=${_psm_fmu_dir}/binaries/linux64/PollSchumann.so -DSONAME=
                     -P ${_psm_fmu_repo}/examples_c/check_soname.cmake)
  endif()
endif()
