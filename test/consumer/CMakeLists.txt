# A tiny project that uses an installed dirfield through find_package (scripts/test.sh builds it).
cmake_minimum_required(VERSION 3.16)
project(dirfield_consumer CXX)
find_package(dirfield 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dirfield::dirfield)
