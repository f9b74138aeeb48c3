# vishist: visibility histograms for direct volume rendering, computed with OpenCL.
cmake_minimum_required(VERSION 3.25)
project(vishist VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CL_HPP_TARGET_OPENCL_VERSION 120)

option(VISHIST_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VISHIST_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Sanitizers and fuzzing (docs/reliability.md): VISHIST_SANITIZE builds everything with ASan + UBSan (scripts/sanitize.sh
# runs the whole suite so); VISHIST_FUZZ (clang only) adds libFuzzer coverage and the harnesses of tests/fuzz/.
option(VISHIST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VISHIST_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang; implies VISHIST_SANITIZE)" OFF)
if(VISHIST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VISHIST_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ (see scripts/fuzz.sh)")
  endif()
  set(VISHIST_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# One list of sanitizer flags: the build uses it, and the install test (tests/api) builds the installed example with it
# (an uninstrumented program cannot load the instrumented libvishist.so: the ASan runtime must come first).
set(VISHIST_SANITIZE_COMPILE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
set(VISHIST_SANITIZE_LINK_FLAGS -fsanitize=address,undefined)
if(VISHIST_SANITIZE)
  add_compile_options(${VISHIST_SANITIZE_COMPILE_FLAGS})
  add_link_options(${VISHIST_SANITIZE_LINK_FLAGS})
endif()

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Readers of the field's formats: GDCM for DICOM, pugixml for VTK XML and the XML TF files, libbz2 for NRRD bzip2.
find_package(GDCM REQUIRED)
find_package(pugixml REQUIRED)
find_package(BZip2 REQUIRED)
find_package(NLopt REQUIRED)  # bound-constrained quasi-Newton of optimize --method gradient

# Kernels are embedded at build time so the installed tool runs from anywhere;
# VISHIST_KERNEL_DIR overrides them at run time for kernel development.
file(GLOB VISHIST_KERNEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
set(VISHIST_EMBEDDED ${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${VISHIST_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VISHIST_EMBEDDED} -DDIR=${CMAKE_SOURCE_DIR}/kernels
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${VISHIST_KERNEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels")

file(GLOB_RECURSE VISHIST_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER VISHIST_CORE_SOURCES EXCLUDE REGEX "/src/(cli|api|dist|serve)/")
add_library(vishist_core STATIC ${VISHIST_CORE_SOURCES} ${VISHIST_EMBEDDED})
target_include_directories(vishist_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/kernels)
# The settings table include/vishist/histogram_settings.def (src/core/histogram_settings.cpp builds its rows from it).
target_include_directories(vishist_core PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(vishist_core PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)
target_link_libraries(vishist_core PUBLIC OpenCL::OpenCL glm::glm ZLIB::ZLIB OpenImageIO::OpenImageIO
  nlohmann_json::nlohmann_json Threads::Threads gdcmMSFF pugixml::pugixml BZip2::BZip2 NLopt::nlopt)
target_compile_options(vishist_core PRIVATE -Wall -Wextra)

# src/dist: work split across MPI ranks (docs/scale-out.md), the only code that calls MPI. Open MPI is optional:
# VISHIST_MPI defaults to ON when found; without it the same code runs as a world of one process.
# (The CXX component without the deprecated C++ bindings: the project enables no C compiler, and src/dist calls the C API.)
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(VISHIST_MPI "Split histogram, sweep and optimize across MPI ranks (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
file(GLOB VISHIST_DIST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/dist/*.cpp)
add_library(vishist_dist STATIC ${VISHIST_DIST_SOURCES})
target_link_libraries(vishist_dist PUBLIC vishist_core)
target_compile_options(vishist_dist PRIVATE -Wall -Wextra)
if(VISHIST_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "VISHIST_MPI is ON but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  target_link_libraries(vishist_dist PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vishist_dist PRIVATE VISHIST_HAVE_MPI)
  message(STATUS "vishist: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE}): histogram, sweep and optimize run across ranks")
endif()

include(cmake/vishist_api.cmake)

# src/serve: `vishist serve`, the studio (docs/studio.md): cpp-httplib on 127.0.0.1, the page of web/ embedded.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB_RECURSE VISHIST_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/*)
set(VISHIST_EMBEDDED_WEB ${CMAKE_BINARY_DIR}/generated/embedded_web.cpp)
add_custom_command(
  OUTPUT ${VISHIST_EMBEDDED_WEB}
  COMMAND ${CMAKE_COMMAND} -DOUT=${VISHIST_EMBEDDED_WEB} -DDIR=${CMAKE_SOURCE_DIR}/web
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${VISHIST_WEB_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding the studio page")
file(GLOB VISHIST_SERVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/serve/*.cpp)
add_library(vishist_serve STATIC ${VISHIST_SERVE_SOURCES} ${VISHIST_EMBEDDED_WEB} $<TARGET_OBJECTS:vishist_api_objects>)
target_include_directories(vishist_serve PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(vishist_serve PUBLIC vishist_core PkgConfig::HTTPLIB)
target_compile_options(vishist_serve PRIVATE -Wall -Wextra)

file(GLOB VISHIST_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(vishist ${VISHIST_CLI_SOURCES})
target_link_libraries(vishist PRIVATE vishist_dist vishist_serve CLI11::CLI11)
target_compile_options(vishist PRIVATE -Wall -Wextra)
install(TARGETS vishist)

# OpenImageIO as a module the executable loads on first use (src/cli/image_module.cpp defines the codec's functions
# in place of src/image/oiio_codec.cpp, and --as-needed drops the unused OpenImageIO from its libraries): loading
# OpenImageIO costs ~125 MB of resident memory that `histogram` does not need (docs/performance.md "Peak memory").
include(GNUInstallDirs)
add_library(vishist_oiio MODULE ${CMAKE_SOURCE_DIR}/src/image/oiio_codec.cpp)
target_include_directories(vishist_oiio PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vishist_oiio PRIVATE OpenImageIO::OpenImageIO)
target_compile_options(vishist_oiio PRIVATE -Wall -Wextra)
set_target_properties(vishist_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS vishist_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vishist)
file(RELATIVE_PATH VISHIST_OIIO_RELDIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/vishist)
target_compile_definitions(vishist PRIVATE VISHIST_OIIO_MODULE_NAME="libvishist_oiio.so"
  VISHIST_OIIO_MODULE_RELDIR="${VISHIST_OIIO_RELDIR}" VISHIST_OIIO_MODULE_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/vishist")
target_link_options(vishist PRIVATE -Wl,--as-needed)
add_dependencies(vishist vishist_oiio)

if(VISHIST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VISHIST_BUILD_BENCH)
  add_subdirectory(bench)
endif()
