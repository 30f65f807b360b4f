# A third-party host: find_package(delone) from an installed prefix, link delone::delone.
cmake_minimum_required(VERSION 3.20)
project(delone_consumer C CXX)
find_package(delone 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_compile_features(consumer PRIVATE cxx_std_17)
target_link_libraries(consumer PRIVATE delone::delone)
