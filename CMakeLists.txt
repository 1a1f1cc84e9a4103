cmake_minimum_required(VERSION 3.25)
project(pmtok VERSION 1.1.1 LANGUAGES CXX
        DESCRIPTION "Progressive-mesh token sequences for mesh generative models")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PMTOK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PMTOK_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(PMTOK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PMTOK_BUILD_PYTHON "Build the Python module (pybind11, numpy)" ON)
option(PMTOK_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies ASan and UBSan)" OFF)
option(PMTOK_WERROR "Treat warnings as errors (CI turns it on)" OFF)
set(PMTOK_WARNINGS -Wall -Wextra -Wshadow)
if(PMTOK_WERROR)
  list(APPEND PMTOK_WARNINGS -Werror)
endif()
# GCC 12 reports false -Wmaybe-uninitialized warnings inside system headers: Eigen's 4x4 matrices
# that CGAL's quadrics use, OpenMesh's PropertyT::push_back, and with the sanitizers libstdc++'s
# <regex>. The files that include them add this; clang has no such warning.
set(PMTOK_NO_FALSE_UNINITIALIZED "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(PMTOK_NO_FALSE_UNINITIALIZED -Wno-maybe-uninitialized)
endif()
if(PMTOK_BUILD_TESTS)
  enable_testing()  # before any directory adds a test (python/ adds the pytest suite)
endif()

if(PMTOK_SANITIZE OR PMTOK_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PMTOK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PMTOK_FUZZ needs clang (libFuzzer): CXX=clang++ cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(CGAL REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)  # PNG strips (src/pictures)

# ---- the library -------------------------------------------------------------------------------
file(GLOB_RECURSE PMTOK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
include(cmake/ViewerAssets.cmake)  # the page and three.js that pmtok view writes
add_library(pmtok ${PMTOK_SOURCES} ${PMTOK_VIEWER_ASSETS})
add_library(pmtok::pmtok ALIAS pmtok)
target_include_directories(pmtok
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(pmtok PUBLIC cxx_std_17)
# Token sequences must not depend on the build (docs/format.md, "Determinism"): no fused
# multiply-adds the source does not write. After CMAKE_CXX_FLAGS on the command line, so it wins;
# src/util/fp.hpp also refuses -ffast-math and rounds its products whatever this says.
target_compile_options(pmtok PRIVATE ${PMTOK_WARNINGS} -ffp-contract=off)
target_compile_definitions(pmtok PRIVATE PMTOK_VERSION="${PROJECT_VERSION}" CGAL_DISABLE_GMP=1)
# What a static libpmtok's users must link (pmtokTargets.cmake; pmtokConfig.cmake finds them): only
# the libraries it calls. CGAL, Eigen and nlohmann_json are header-only here (CGAL_DISABLE_GMP: no
# gmp/mpfr calls), so BUILD_INTERFACE keeps them, and the gmp/mpfr that CGAL::CGAL names, out.
# A shared libpmtok links all of them itself.
target_link_libraries(pmtok PRIVATE $<BUILD_INTERFACE:CGAL::CGAL> $<BUILD_INTERFACE:Eigen3::Eigen>
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> TinyGLTF::TinyGLTF ZLIB::ZLIB Threads::Threads)
# -DBUILD_SHARED_LIBS=ON: libpmtok.so.MAJOR, whose ABI changes only with the major version.
set_target_properties(pmtok PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_source_files_properties(src/progressive/simplify_cgal.cpp src/progressive/simplify_reference.cpp
                            PROPERTIES COMPILE_OPTIONS "${PMTOK_NO_FALSE_UNINITIALIZED}")

# ---- the command-line tool ---------------------------------------------------------------------
find_package(CLI11 REQUIRED)
file(GLOB PMTOK_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_executable(pmtok_cli ${PMTOK_TOOL_SOURCES})
set_target_properties(pmtok_cli PROPERTIES OUTPUT_NAME pmtok)
target_compile_options(pmtok_cli PRIVATE ${PMTOK_WARNINGS})
target_link_libraries(pmtok_cli PRIVATE pmtok CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)

# ---- install, package config, pkg-config, Debian package ---------------------------------------
include(cmake/Install.cmake)

if(PMTOK_BUILD_TESTS)
  enable_testing()  # before python/, whose pytest suite is a CTest test
endif()

# ---- the Python module -------------------------------------------------------------------------
if(PMTOK_BUILD_PYTHON)
  # Debian's interpreter, where python3-numpy and python3-torch install: another python3 may come
  # first on PATH. -DPython_EXECUTABLE=... chooses another on purpose.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()

# ---- tests -------------------------------------------------------------------------------------
if(PMTOK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PMTOK_FUZZ)
  add_subdirectory(fuzz)
endif()
if(PMTOK_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# ---- the Debian package (cpack -G DEB) -----------------------------------------------------------
include(cmake/DebianPackage.cmake)
