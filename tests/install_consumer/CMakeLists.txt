# A user project of the installed package: find_package(asekit) + asekit::asekit.
cmake_minimum_required(VERSION 3.25)
project(asekit_consumer LANGUAGES CXX)
find_package(asekit REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE asekit::asekit)
