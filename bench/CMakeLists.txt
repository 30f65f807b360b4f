# Benchmarks: Delone and its peers on the same input in one run (see bench/README.md).
find_package(CGAL REQUIRED)

add_executable(delone_bench_oracle oracle_bench.cpp)
target_link_libraries(delone_bench_oracle PRIVATE delone_internal CGAL::CGAL TBB::tbb)
delone_strict(delone_bench_oracle)

add_executable(delone_bench_gltf gltf_io_bench.cpp)
target_link_libraries(delone_bench_gltf PRIVATE delone::delone)
delone_strict(delone_bench_gltf)
