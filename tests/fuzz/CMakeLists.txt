# libFuzzer targets (clang): the glTF, OBJ, OFF, PLY, STL and XYZ readers and the parameter
# validator, with AddressSanitizer and UndefinedBehaviorSanitizer. A project of its own,
# built by run_fuzzers.sh with clang; it compiles formats/ and the validator from the tree.
cmake_minimum_required(VERSION 3.20)
project(delone_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
get_filename_component(DELONE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(TinyGLTF REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
function(delone_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_compile_options(${sanitize} -fsanitize=fuzzer-no-link -D_GLIBCXX_ASSERTIONS)
add_link_options(-fsanitize=address,undefined)
add_subdirectory(${DELONE_ROOT}/formats formats)

foreach(format glb gltf obj off ply stl xyz)
  add_executable(fuzz_${format} fuzz_mesh_reader.cpp)
  delone_strict(fuzz_${format})
  target_compile_definitions(fuzz_${format} PRIVATE FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE delone_formats)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_parameters fuzz_parameters.cpp ${DELONE_ROOT}/engine/src/parameter_schema.cpp)
delone_strict(fuzz_parameters)
target_include_directories(fuzz_parameters PRIVATE ${DELONE_ROOT}/engine/src)
target_link_libraries(fuzz_parameters PRIVATE delone_formats)
target_link_options(fuzz_parameters PRIVATE -fsanitize=fuzzer)
