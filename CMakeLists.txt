cmake_minimum_required(VERSION 3.22)
project(roamer_dds VERSION 0.1.0 LANGUAGES CXX C)

# ROAMER-DDS: radar-aided LiDAR-inertial state estimation as Fast DDS services.
# Layout: common/ (pure core libraries + the one transport library), services/ (thin mains),
# tools/ (simulator, evaluation, record, topic tool), tests/ (mirrors common/), idl/ (topics).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ROAMER_BUILD_TESTS "Build unit and integration tests" ON)
option(ROAMER_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(ROAMER_BUILD_FUZZERS "Build libFuzzer targets (needs clang; instruments the whole build dir)" OFF)
option(ROAMER_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ROAMER_PCH "Precompiled headers (cmake/RoamerHelpers.cmake)" ON)

# Sanitizer build dirs (tools/roamer test makes build-asan and build-fuzz). The flags go on every
# target of the dir, so the libraries under test are instrumented, not only the test mains.
# -fno-sanitize-recover makes any undefined behaviour fail the test instead of printing a line.
set(ROAMER_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
if(ROAMER_BUILD_FUZZERS OR ROAMER_SANITIZE)
  # Eigen stops trusting glibc's 16-byte malloc alignment under __SANITIZE_ADDRESS__ and then frees
  # with its own offset header, so an Eigen matrix allocated in an uninstrumented library (Debian's
  # Ceres: GradientChecker::ProbeResults) and freed in our code reads 8 bytes before the block
  # (ASan heap-buffer-overflow in handmade_aligned_free, test_estimation_factors). malloc is
  # 16-byte aligned on x86-64 with or without ASan: say so, as the uninstrumented library assumes.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(ROAMER_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROAMER_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  # Coverage feedback in every library; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link ${ROAMER_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
elseif(ROAMER_SANITIZE)
  add_compile_options(${ROAMER_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/RoamerHelpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(Threads REQUIRED)
# Header-only: tool command lines (Debian libcli11-dev) and JSON (nlohmann-json3-dev).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
if(ROAMER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(ROAMER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

roamer_pch_providers()

# Installed layout: binaries in bin/, configs in etc/roamer, profiles in share/roamer/profiles.
set(ROAMER_CONFIG_INSTALL_DIR "${CMAKE_INSTALL_SYSCONFDIR}/roamer")
set(ROAMER_SHARE_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/roamer")
# Source-tree paths handed to tests so they find configs and profiles without installing.
set(ROAMER_SOURCE_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config")
set(ROAMER_SOURCE_DEPLOY_DIR "${CMAKE_SOURCE_DIR}/deploy")

add_subdirectory(idl)
roamer_add_subdirectories(common)
roamer_add_subdirectories(services)
roamer_add_subdirectories(tools)
add_subdirectory(deploy)
file(GLOB ROAMER_CONFIG_FILES ${CMAKE_SOURCE_DIR}/config/*.yaml)
install(FILES ${ROAMER_CONFIG_FILES} DESTINATION ${ROAMER_CONFIG_INSTALL_DIR})
if(ROAMER_BUILD_TESTS)
  roamer_add_subdirectories(tests)
endif()
