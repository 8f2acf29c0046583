# A project of one's own that adds a model to stickslip without touching the library: it uses
# the INSTALLED package (find_package(stickslip)) and compiles the integrator for its model
# (duffing_block.hpp); the analyses are the library's, compiled once per state size. Built and run by the test suite against a fresh
# install (tests/user_model.cmake); oracle.py checks its numbers against numpy/scipy.
cmake_minimum_required(VERSION 3.25)
project(stickslip_user_model LANGUAGES CXX)
find_package(stickslip REQUIRED)
add_executable(user_model user_model.cpp)
target_link_libraries(user_model PRIVATE stickslip::stickslip)
