# An agent project of its own, outside herd's tree: a sheep and a sheepdog written against the
# C++ SDK of an installed herd (cmake -DCMAKE_PREFIX_PATH=P, where `cmake --install` put herd).
cmake_minimum_required(VERSION 3.16)
project(herd_example_agents LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(herd REQUIRED)

add_executable(my-sheep my_sheep.cpp)
target_link_libraries(my-sheep PRIVATE herd::agent)

add_executable(my-sheepdog my_sheepdog.cpp)
target_link_libraries(my-sheepdog PRIVATE herd::agent)
