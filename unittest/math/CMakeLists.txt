# GoogleTest unit tests of the header-only math layer (src/ASPH-TRIBO/asph_math.h, the pair
# evaluator asph_pair_eval.h, the per-atom math asph_atom_math.h) against the Eigen
# references asph_pair_reference.h and asph_math.h; no LAMMPS.
# Added by unittest/CMakeLists.txt; also builds on its own: cmake -S unittest/math -B build-math
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(asphtribo_math_tests LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)    # the lattice sums take ~10 s unoptimised, 0.1 s optimised
  endif()
  enable_testing()
endif()

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 REQUIRED NO_MODULE)
endif()
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

get_filename_component(ASPHTRIBO_MATH_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../../src/ASPH-TRIBO ABSOLUTE)

# the pair loop and its cluster list are LAMMPS-free too (test_cluster_loop.cpp); the
# loop's files need the package's -fno-trapping-math (CMakeLists.txt)
set(_loop_src ${ASPHTRIBO_MATH_INCLUDE}/pair_asph_cluster.cpp
              ${ASPHTRIBO_MATH_INCLUDE}/pair_asph_dispatch.cpp)
add_executable(test_asph_math test_kernel.cpp test_tensor.cpp test_vexp.cpp
               test_pair_eval.cpp test_atom_math.cpp test_cluster_loop.cpp ${_loop_src})
set_source_files_properties(${_loop_src} TARGET_DIRECTORY test_asph_math
                            PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(SOURCE ${ASPHTRIBO_MATH_INCLUDE}/pair_asph_dispatch.cpp TARGET_DIRECTORY
               test_asph_math APPEND PROPERTY COMPILE_OPTIONS -fschedule-insns -fsched-pressure)
endif()
target_include_directories(test_asph_math PRIVATE ${ASPHTRIBO_MATH_INCLUDE})
target_link_libraries(test_asph_math PRIVATE Eigen3::Eigen GTest::gtest_main)
target_compile_features(test_asph_math PRIVATE cxx_std_17)
target_compile_options(test_asph_math PRIVATE -Wall -Wextra -fopenmp-simd)
gtest_discover_tests(test_asph_math TEST_PREFIX "math." DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
