find_package(GTest REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)

file(GLOB PMTOK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pmtok_tests ${PMTOK_TEST_SOURCES})
target_compile_options(pmtok_tests PRIVATE ${PMTOK_WARNINGS})
target_include_directories(pmtok_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(pmtok_tests PRIVATE
  PMTOK_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  PMTOK_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  PMTOK_JS_DIR="${CMAKE_SOURCE_DIR}/js"
  PMTOK_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus"
  PMTOK_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/../shared/reference"
  PMTOK_CLI="$<TARGET_FILE:pmtok_cli>"
  PMTOK_VERSION="${PROJECT_VERSION}")
target_link_libraries(pmtok_tests PRIVATE pmtok GTest::gtest GTest::gtest_main OpenMeshCore
                      CGAL::CGAL TinyGLTF::TinyGLTF ZLIB::ZLIB nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(pmtok_tests pmtok_cli)
include(GoogleTest)
gtest_discover_tests(pmtok_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# OpenMesh (test_oracle.cpp) and, with the sanitizers, <regex> (test_cli.cpp): see PMTOK_NO_FALSE_UNINITIALIZED.
set_source_files_properties(test_oracle.cpp PROPERTIES COMPILE_OPTIONS "${PMTOK_NO_FALSE_UNINITIALIZED}")
if(PMTOK_SANITIZE OR PMTOK_FUZZ)
  set_source_files_properties(test_cli.cpp PROPERTIES COMPILE_OPTIONS "${PMTOK_NO_FALSE_UNINITIALIZED}")
endif()
# The golden meshes' generators (sin, cos, sqrt) must give the same inputs on every build of the tests.
set_source_files_properties(test_determinism.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The view page in headless Chromium, driven by playwright-core (js/, npm ci): exit 77 is a skip.
find_program(PMTOK_NODE node)
if(PMTOK_NODE)
  add_test(NAME view_page_chromium
           COMMAND ${PMTOK_NODE} ${CMAKE_SOURCE_DIR}/js/test_view.mjs $<TARGET_FILE:pmtok_cli>
                   ${CMAKE_SOURCE_DIR}/data/bunny.obj ${CMAKE_CURRENT_BINARY_DIR}/view_page_chromium)
  set_tests_properties(view_page_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "node not found: the view page's Chromium test is not registered")
endif()
