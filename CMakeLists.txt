# Sweep: a spectral path tracer for focus-sweep camera research.
# Every source folder is globbed (CONFIGURE_DEPENDS) so that adding a plugin is adding one file:
# plugins register themselves by static initialisers, and the objects are linked whole (an OBJECT
# library) so that no registration is dropped by the linker.
cmake_minimum_required(VERSION 3.25)
project(sweep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -march=native would make CI binaries differ from developers'; AVX2 is on every machine here and
# Embree picks its own kernels at run time anyway.
# -fno-math-errno: sqrt and friends compile to single instructions instead of a guarded libm call
# (results are identical; only errno, which nothing reads, is no longer set).
add_compile_options(-Wall -Wextra -Wno-unused-parameter -mavx2 -mfma -fno-math-errno)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
find_library(FFTW3F_THREADS_LIB fftw3f_threads REQUIRED)

# Debian's OIIO target names /usr/include/opencv4, which exists only with libopencv-dev.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4$")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")

# --- Build-time spectral tables: CIE 1931 CMFs and D65 from colord-data, and the Jakob-Hanika
# sigmoid-polynomial coefficient table fitted by our own optimiser (renderer/tools).
set(SWEEP_CMF_FILE /usr/share/colord/cmf/CIE1931-2deg-XYZ.cmf CACHE FILEPATH "CIE 1931 2-degree CMF (CGATS)")
set(SWEEP_D65_FILE /usr/share/colord/illuminant/CIE-D65.sp CACHE FILEPATH "CIE D65 (CGATS)")
set(SWEEP_RGB2SPEC_RES 32 CACHE STRING "Resolution of the RGB-to-spectrum table per axis")
add_executable(spectral_tables_gen renderer/tools/spectral_tables_gen.cpp renderer/tools/cgats.cpp renderer/rgb2spec_fit.cpp)
target_include_directories(spectral_tables_gen PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(spectral_tables_gen PRIVATE TBB::tbb)
set(SPECTRAL_TABLES_CPP ${CMAKE_BINARY_DIR}/generated/spectral_tables.cpp)
add_custom_command(
  OUTPUT ${SPECTRAL_TABLES_CPP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND spectral_tables_gen ${SWEEP_CMF_FILE} ${SWEEP_D65_FILE} ${SWEEP_RGB2SPEC_RES} ${SPECTRAL_TABLES_CPP}
  DEPENDS spectral_tables_gen ${SWEEP_CMF_FILE} ${SWEEP_D65_FILE}
  COMMENT "Fitting the RGB-to-spectrum table (${SWEEP_RGB2SPEC_RES}^3 x 3) and embedding the CIE tables")

# --- The library: every .cpp under the source folders except the CLI entry point and tools.
file(GLOB_RECURSE SWEEP_SOURCES CONFIGURE_DEPENDS
  renderer/*.cpp camera/*.cpp integrators/*.cpp post/*.cpp)
list(FILTER SWEEP_SOURCES EXCLUDE REGEX "/renderer/tools/|/renderer/oiio/|/renderer/main\\.cpp$")
add_library(sweep_objs OBJECT ${SWEEP_SOURCES} ${SPECTRAL_TABLES_CPP})
target_include_directories(sweep_objs PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(sweep_objs PUBLIC
  SWEEP_VERSION="${PROJECT_VERSION}"
  SWEEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(sweep_objs PUBLIC
  embree TBB::tbb OpenEXR::OpenEXR nlohmann_json::nlohmann_json
  tinyobjloader::tinyobjloader CLI11::CLI11 PkgConfig::FFTW3F ${FFTW3F_THREADS_LIB} Threads::Threads ${CMAKE_DL_LIBS})

# OpenImageIO (every format but EXR) lives in a module loaded on first use: Debian's OIIO links
# ~260 shared libraries, which would cost every command most of a second at start-up.
add_library(sweep_oiio MODULE renderer/oiio/oiio_module.cpp)
target_include_directories(sweep_oiio PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(sweep_oiio PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
set_target_properties(sweep_oiio PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(sweep_objs PRIVATE SWEEP_OIIO_MODULE="$<TARGET_FILE:sweep_oiio>")

add_executable(sweep renderer/main.cpp)
target_link_libraries(sweep PRIVATE sweep_objs)
add_dependencies(sweep sweep_oiio)

# --- Tests: one Catch2 binary; every TEST_CASE becomes a ctest test. Tests tagged [heavy] get the
# ctest label "heavy" and are left out of the default run (README: ctest -L heavy runs them).
enable_testing()
file(GLOB_RECURSE SWEEP_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
# catch_discover_tests hands test names to CMake as a list, and a '[' or ']' in a name breaks it
# (tests silently merge into one): refuse such names here rather than lose tests.
foreach(_f ${SWEEP_TEST_SOURCES})
  file(STRINGS ${_f} _bad REGEX "TEST_CASE\\(\"[^\"]*(\\[|\\])")
  if(_bad)
    message(FATAL_ERROR "${_f}: a TEST_CASE name contains '[' or ']', which breaks ctest discovery")
  endif()
endforeach()
add_executable(sweep_tests ${SWEEP_TEST_SOURCES})
target_link_libraries(sweep_tests PRIVATE sweep_objs Catch2::Catch2WithMain)
target_compile_definitions(sweep_tests PRIVATE SWEEP_BINARY="$<TARGET_FILE:sweep>")
add_dependencies(sweep_tests sweep)
include(Catch)
catch_discover_tests(sweep_tests TEST_SPEC "~[heavy]" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
catch_discover_tests(sweep_tests TEST_SPEC "[heavy]" TEST_PREFIX "heavy: " PROPERTIES LABELS heavy
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
