# A project that uses an installed enrich: configure it with
#   cmake -S tests/downstream -B B -DCMAKE_PREFIX_PATH=P
# where P is the prefix of `cmake --install build --prefix P`
# (ctest's downstream_package runs exactly that, tests/downstream/run).
cmake_minimum_required(VERSION 3.22)
project(enrich_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_EXTENSIONS ON)
find_package(enrich 0.1 REQUIRED)
add_executable(exact_point exact_point.cpp)
target_link_libraries(exact_point PRIVATE enrich::enrich)
