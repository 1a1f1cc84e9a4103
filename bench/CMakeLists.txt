# pmtok_bench (Google Benchmark: pmtok against CGAL, OpenMesh, meshoptimizer) and
# pmtok_bench_memory (peak memory per face of one large encode). See docs/performance.md.
find_package(benchmark REQUIRED)
# CONFIG: CGAL ships a FindOpenMesh module that would shadow OpenMesh's own package config.
find_package(OpenMesh REQUIRED CONFIG)
find_package(meshoptimizer REQUIRED)

add_library(pmtok_bench_cases STATIC cases.cpp)
# The generators live in tests/generators.hpp, included as "tests/generators.hpp".
target_include_directories(pmtok_bench_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(pmtok_bench_cases PUBLIC pmtok)
target_compile_options(pmtok_bench_cases PRIVATE ${PMTOK_WARNINGS})

add_executable(pmtok_bench bench_pmtok.cpp peers.cpp latency.cpp)
target_compile_options(pmtok_bench PRIVATE ${PMTOK_WARNINGS})
# CGAL's quadrics and OpenMesh: see PMTOK_NO_FALSE_UNINITIALIZED.
set_source_files_properties(peers.cpp PROPERTIES COMPILE_OPTIONS "${PMTOK_NO_FALSE_UNINITIALIZED}")
target_compile_definitions(pmtok_bench PRIVATE
  PMTOK_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PMTOK_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus/dev"
  CGAL_DISABLE_GMP=1)
target_link_libraries(pmtok_bench PRIVATE pmtok_bench_cases pmtok benchmark::benchmark CGAL::CGAL Eigen3::Eigen
                      OpenMeshCore OpenMeshTools meshoptimizer::meshoptimizer Threads::Threads)

add_executable(pmtok_bench_memory memory.cpp)
target_compile_options(pmtok_bench_memory PRIVATE ${PMTOK_WARNINGS})
target_link_libraries(pmtok_bench_memory PRIVATE pmtok_bench_cases pmtok)

# split_fields: the compact layout's split fields on a corpus, one line per split, for costing
# candidate layouts offline (docs/format.md, "Why joint tokens"). Internal headers: it replays the
# decoder's own mesh.
add_executable(pmtok_split_fields split_fields.cpp)
target_compile_options(pmtok_split_fields PRIVATE ${PMTOK_WARNINGS})
target_include_directories(pmtok_split_fields PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pmtok_split_fields PRIVATE pmtok)
