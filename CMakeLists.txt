# jeterosion: 2D DEM-LBM simulator of jet erosion onset.
# Module = folder = library = test folder. Dependencies are Debian 12 packages; nothing is downloaded.
cmake_minimum_required(VERSION 3.22)
project(jeterosion VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JE_NATIVE "Optimise for the build machine (-march=native)" ON)
option(JE_WITH_MPI "Build the MPI study driver when Open MPI is found" ON)
option(JE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(JE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
option(JE_WERROR "Treat compiler warnings as errors (scripts/test.sh turns it on under CI)" OFF)

# -Wno-restrict: GCC 12 at -O3 reports false -Wrestrict overlaps inside libstdc++'s inlined
# std::string copies (GCC bug 105329; seen in sim/scene/parse.cpp as a memcpy "accessing
# 9223372036854775810 or more bytes"), not in our code.
add_compile_options(-Wall -Wextra -Wno-restrict)
if(JE_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(JE_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(JE_HAVE_MPI OFF)
if(JE_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(JE_HAVE_MPI ON)
  endif()
endif()
message(STATUS "jeterosion: MPI study driver ${JE_HAVE_MPI}")

# ---- sim: one library made of sub-modules (each a folder and a test folder) ----
# sim never includes GL, ImGui or libpng headers (checked by a test).
function(je_sim_module name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sim/${name}/*.cpp)
  add_library(sim_${name} STATIC ${_src})
  target_include_directories(sim_${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(sim_${name} PUBLIC OpenMP::OpenMP_CXX ${ARGN})
  if(NOT _src)
    target_sources(sim_${name} PRIVATE ${CMAKE_SOURCE_DIR}/sim/core/empty.cpp)
  endif()
endfunction()

je_sim_module(core)
je_sim_module(lbm      sim_core)
je_sim_module(dem      sim_core sim_io)
je_sim_module(coupling sim_lbm sim_dem)
je_sim_module(io       sim_core nlohmann_json::nlohmann_json)
je_sim_module(scene    sim_core tomlplusplus::tomlplusplus)
je_sim_module(units    sim_scene sim_dem sim_lbm)
je_sim_module(probe    sim_core)
je_sim_module(simulation sim_units sim_lbm sim_dem sim_coupling sim_probe sim_io)
add_library(sim INTERFACE)
target_link_libraries(sim INTERFACE sim_simulation)

# ---- render: reads only sim/view.hpp ----
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "libimgui-dev backend sources missing at ${IMGUI_BACKEND_DIR} (reinstall libimgui-dev)")
endif()
add_library(imgui_gl3_osmesa STATIC render/backend/imgui_gl3_osmesa.cpp)
target_include_directories(imgui_gl3_osmesa PRIVATE ${IMGUI_BACKEND_DIR} /usr/include/imgui/backends)
target_link_libraries(imgui_gl3_osmesa PUBLIC PkgConfig::IMGUI PkgConfig::OSMESA)
target_compile_options(imgui_gl3_osmesa PRIVATE -w)

file(GLOB RENDER_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.cpp)
add_library(render STATIC ${RENDER_SRC} ${CMAKE_SOURCE_DIR}/sim/core/empty.cpp)
target_include_directories(render PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(render PUBLIC sim_core sim_io imgui_gl3_osmesa PNG::PNG OpenMP::OpenMP_CXX)

# ---- app: CLI wiring, files, output cadence ----
file(GLOB APP_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
list(REMOVE_ITEM APP_SRC ${CMAKE_SOURCE_DIR}/app/main.cpp)
add_library(app STATIC ${APP_SRC} ${CMAKE_SOURCE_DIR}/sim/core/empty.cpp)
target_include_directories(app PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(app PUBLIC sim render CLI11::CLI11)
target_compile_definitions(app PUBLIC JE_VERSION="${PROJECT_VERSION}"
  JE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(JE_HAVE_MPI)
  target_link_libraries(app PUBLIC MPI::MPI_CXX)
  target_compile_definitions(app PUBLIC JE_HAVE_MPI=1)
endif()
add_executable(jeterosion app/main.cpp)
target_link_libraries(jeterosion PRIVATE app)

# ---- tests: one Catch2 executable per test folder ----
if(JE_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  file(GLOB TEST_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tests/*)
  foreach(dir ${TEST_DIRS})
    get_filename_component(mod ${dir} NAME)
    if(IS_DIRECTORY ${dir} AND NOT mod STREQUAL "fuzz")  # tests/fuzz: libFuzzer targets, below
      file(GLOB _tsrc CONFIGURE_DEPENDS ${dir}/*.cpp)
      if(_tsrc)
        add_executable(test_${mod} ${_tsrc})
        # A test folder links only its own module, so a module builds and tests on its own.
        if(TARGET sim_${mod})
          set(_lib sim_${mod})
        elseif(TARGET ${mod})
          set(_lib ${mod})
        else()
          set(_lib app)
        endif()
        target_link_libraries(test_${mod} PRIVATE ${_lib} Catch2::Catch2WithMain)
        target_compile_definitions(test_${mod} PRIVATE JE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
          JE_BINARY="$<TARGET_FILE:jeterosion>")
        if(_lib STREQUAL "app")
          add_dependencies(test_${mod} jeterosion)
        endif()
        # The app tests include the real quick studies (minutes each, both ways): their own
        # cap of 25 min, above ctest's --timeout 600 default for the rest.
        if(mod STREQUAL "app")
          set(_timeout 1500)
        else()
          set(_timeout 600)
        endif()
        # Labels (ctest -L): `fast` = unit, validation and integration tests, the developer's
        # edit-compile-test loop (about 2 min on 2 cores); `slow` = long validation runs (Catch
        # tag [slow]); `study` = the real quick studies (tag [studies], minutes each).
        # scripts/test.sh and CI run all three.
        # --warn NoTests: a test whose spec matches nothing fails instead of passing silently (a
        # ';' in a TEST_CASE name cuts its ctest spec in two, and both halves matched nothing).
        catch_discover_tests(test_${mod} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
          TEST_SPEC "~[studies]~[slow]~[.]" EXTRA_ARGS --warn NoTests
          PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT ${_timeout} LABELS fast)
        # The slow / study discoveries only for folders whose sources carry the tag (Catch's
        # discovery warns "contains no tests" for an empty spec); the test sources are configure
        # dependencies, so a folder's first [slow] test re-runs CMake and is found.
        set(_has_slow FALSE)
        set(_has_studies FALSE)
        foreach(_f ${_tsrc})
          set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
          file(STRINGS ${_f} _hit REGEX "\\[slow\\]")
          if(_hit)
            set(_has_slow TRUE)
          endif()
          file(STRINGS ${_f} _hit REGEX "\\[studies\\]")
          if(_hit)
            set(_has_studies TRUE)
          endif()
        endforeach()
        if(_has_slow)
          catch_discover_tests(test_${mod} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
            TEST_SPEC "[slow]" EXTRA_ARGS --warn NoTests
            PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT ${_timeout} LABELS slow)
        endif()
        if(_has_studies)
          catch_discover_tests(test_${mod} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
            TEST_SPEC "[studies]" EXTRA_ARGS --warn NoTests
            PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT ${_timeout} LABELS study)
        endif()
      endif()
    endif()
  endforeach()
  # The bulk LBM kernel's vectorisation factor, read from GCC's vectoriser report (no timing).
  add_test(NAME lbm_vectorisation_factor
    COMMAND ${CMAKE_COMMAND} -DCXX_ID=${CMAKE_CXX_COMPILER_ID} -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DSRC=${CMAKE_SOURCE_DIR}/sim/lbm/collision.cpp -P ${CMAKE_SOURCE_DIR}/tests/lbm/check_vf.cmake
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(lbm_vectorisation_factor PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: " LABELS fast
    TIMEOUT 600)
endif()
if(JE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
