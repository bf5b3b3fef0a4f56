cmake_minimum_required(VERSION 3.22)
project(enrich VERSION 0.1.0 LANGUAGES CXX)

# Finite elements enriched with mesh-less particle shape functions
# (Fernández-Méndez, Díez, Huerta): one templated engine, instantiated for
# double, long double, exact GMP rationals and MPFR at a run-time precision.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # gnu++20: float128 and friends need GNU extensions
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# ccache (Debian package ccache, installed by .ci/setup) shares compiled objects
# between the build trees of CI's stages and the mutation harness's rebuilds.
find_program(ENRICH_CCACHE ccache)
if(ENRICH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ENRICH_CCACHE})
endif()

# Every dependency is a Debian package; a missing one stops configuration with
# the package to install.
function(enrich_require found debian_package what)
  if(NOT ${found})
    message(FATAL_ERROR "enrich needs ${what}: install the Debian package '${debian_package}' "
                        "(apt-get install ${debian_package})")
  endif()
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
enrich_require(Eigen3_FOUND libeigen3-dev "Eigen 3.4")
find_package(Boost 1.74 QUIET)
enrich_require(Boost_FOUND libboost-dev "Boost.Multiprecision")
find_package(PkgConfig QUIET)
enrich_require(PKG_CONFIG_FOUND pkgconf "pkg-config")
pkg_check_modules(GMP QUIET IMPORTED_TARGET gmp)
enrich_require(GMP_FOUND libgmp-dev "GMP")
pkg_check_modules(MPFR QUIET IMPORTED_TARGET mpfr)
enrich_require(MPFR_FOUND libmpfr-dev "MPFR")
find_package(tomlplusplus QUIET)
enrich_require(tomlplusplus_FOUND libtomlplusplus-dev "toml++")
find_package(nlohmann_json 3.10 QUIET)
enrich_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")
find_package(CLI11 QUIET)
enrich_require(CLI11_FOUND libcli11-dev "CLI11")
find_package(nanoflann QUIET)
enrich_require(nanoflann_FOUND libnanoflann-dev "nanoflann (the k-d tree of point clouds)")

add_compile_options(-Wall -Wextra -Wpedantic)

# Reliability (issue 8): ENRICH_SANITIZE builds everything with
# AddressSanitizer + UndefinedBehaviorSanitizer (any report aborts the test);
# ENRICH_FUZZ (clang only) adds the libFuzzer targets of tests/fuzz/.
option(ENRICH_SANITIZE "build with -fsanitize=address,undefined" OFF)
option(ENRICH_FUZZ "build the libFuzzer targets (clang)" OFF)
if(ENRICH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ENRICH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ENRICH_FUZZ needs clang (CXX=clang++; Debian packages clang, libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(lib)
add_subdirectory(verify)

include(CTest)
if(BUILD_TESTING)
  find_package(doctest QUIET)
  enrich_require(doctest_FOUND doctest-dev "doctest")
  add_subdirectory(tests)
endif()
if(ENRICH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
