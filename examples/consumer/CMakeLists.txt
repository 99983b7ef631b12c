# A program that uses an installed meshwave (README "Library"):
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build consumer-build && consumer-build/consumer IN OUT
cmake_minimum_required(VERSION 3.22)
project(meshwave_consumer LANGUAGES CXX)

find_package(meshwave CONFIG REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE meshwave::meshwave)
