# A program using the installed vishist package: cmake -S examples/cpp -B b -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(vishist_example LANGUAGES CXX)
find_package(vishist 0.1 REQUIRED)
add_executable(histogram_example histogram_example.cpp)
target_link_libraries(histogram_example PRIVATE vishist::vishist)
