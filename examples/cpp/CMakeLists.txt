# A program that uses the installed railflex package (docs/library.md):
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=<railflex prefix>
#   cmake --build build/example && build/example/railflex_example cases/examples/rigid-irr1-300-model4.toml
cmake_minimum_required(VERSION 3.25)
project(railflex_example LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(railflex 0.1 REQUIRED)

add_executable(railflex_example main.cpp)
target_link_libraries(railflex_example PRIVATE railflex::run)
