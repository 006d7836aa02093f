# A C++ project that uses an installed rkse through find_package (ctest consumer_cxx_find_package,
# consumer_readme_snippet; tests/consumer/run.cmake).
cmake_minimum_required(VERSION 3.25)
project(rkse_consumer LANGUAGES CXX)
find_package(rkse REQUIRED COMPONENTS core design)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rkse::core rkse::design)
target_compile_definitions(consumer PRIVATE RKSE_PACKAGE_VERSION="${rkse_VERSION}")
# The README's C++ block, extracted by run.cmake, built as written.
if(README_SNIPPET)
  add_executable(readme_snippet ${README_SNIPPET})
  target_link_libraries(readme_snippet PRIVATE rkse::core rkse::design)
endif()
