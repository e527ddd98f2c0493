# C++ programs built against an installed taws, as a user's project would be:
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<taws prefix>
#   cmake --build build-examples
#   build-examples/plan_factory examples/factory
cmake_minimum_required(VERSION 3.25)
project(taws_examples LANGUAGES CXX)
find_package(taws 0.1 REQUIRED COMPONENTS engine)
add_executable(plan_factory plan_factory.cpp)
target_link_libraries(plan_factory PRIVATE taws::engine)
add_executable(reuse_roadmap reuse_roadmap.cpp)
target_link_libraries(reuse_roadmap PRIVATE taws::engine)
foreach(t plan_factory reuse_roadmap)
  target_compile_features(${t} PRIVATE cxx_std_20)
endforeach()
