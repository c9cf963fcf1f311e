cmake_minimum_required(VERSION 3.22)
project(collision_check LANGUAGES CXX)

find_package(hush 0.1 REQUIRED)

add_executable(collision_check collision_check.cpp)
target_link_libraries(collision_check PRIVATE hush::hush)

# The main job and one rendered episode through the package (hush::study, hush::render).
add_executable(main_job main_job.cpp)
target_link_libraries(main_job PRIVATE hush::hush)
