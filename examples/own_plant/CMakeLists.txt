# An outside project using an installed asmc (README.md here):
#   cmake -S examples/own_plant -B /tmp/own_plant -DCMAKE_PREFIX_PATH=<asmc prefix>
cmake_minimum_required(VERSION 3.25)
project(own_plant LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(asmc 0.1 REQUIRED COMPONENTS model control sim lyapunov)

add_executable(own_plant own_plant.cpp)
target_link_libraries(own_plant PRIVATE asmc::sim asmc::lyapunov)
target_compile_options(own_plant PRIVATE -Wall -Wextra)
