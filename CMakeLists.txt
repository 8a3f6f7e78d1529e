# Sweep: a spectral path tracer for focus-sweep camera research.
#
# Layers (each may include only from its own row and the rows above; scripts/cmake/check_layers.cmake
# enforces it as a test):
#   renderer/ (with base/, materials/, textures/)   the core and the plugin interfaces
#   camera/, integrators/, post/                    plugins and analysis over the core
#   cli/, bench/                                    the `sweep` executable, linked against the core
# The core is one shared library, libsweep.so: plugins register themselves by static initialisers
# when it loads (so no registration is dropped by a linker), and out-of-tree plugins link against
# the very same library, so they register into the same registries (find_package(Sweep)).
cmake_minimum_required(VERSION 3.25)
# The minor version counts plugin-ABI changes while the major is 0: 0.2 is SampledSpectrum in one
# __m128 (returned in one register) and the layouts that follow from it. The library's SOVERSION
# and the package's compatibility follow it (SWEEP_SOVERSION below), so a plugin built for 0.1
# needs libsweep.so.0, and the plugin loader refuses a plugin that needs another libsweep.so than
# this one (renderer/plugin_loader.cpp): it would bind to this core's registries and pass values
# through the old layout.
project(sweep VERSION 0.2.0 LANGUAGES CXX)
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SWEEP_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  set(SWEEP_PACKAGE_COMPATIBILITY SameMinorVersion)
else()
  set(SWEEP_SOVERSION ${PROJECT_VERSION_MAJOR})
  set(SWEEP_PACKAGE_COMPATIBILITY SameMajorVersion)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
include(GNUInstallDirs)
# -march=native would make CI binaries differ from developers'; AVX2 is on every machine here and
# Embree picks its own kernels at run time anyway.
# -fno-math-errno: sqrt and friends compile to single instructions instead of a guarded libm call
# (results are identical; only errno, which nothing reads, is no longer set).
# -fno-semantic-interposition: the core is a shared library, and without it every call between two
# of its own functions would go through the PLT and could not be inlined.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -mavx2 -mfma -fno-math-errno -fno-semantic-interposition)
# Fuzzing (scripts/fuzz): with clang (Debian's clang-14 and libclang-rt-14-dev), everything is built
# with AddressSanitizer, UndefinedBehaviorSanitizer (every report fatal) and libFuzzer's coverage,
# and tests/fuzz/ gives the fuzz targets. A separate build tree; the default build is unchanged.
option(SWEEP_FUZZ "Build the libFuzzer targets of tests/fuzz with ASan and UBSan (clang only)" OFF)
if(SWEEP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWEEP_FUZZ needs clang (scripts/fuzz configures clang++-14)")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # The ASan runtime as a shared library (-shared-libasan), found through the RUNPATH: the same
  # runtime can then be preloaded into /usr/bin/python3, which the Python module and the figure
  # scripts' tests need (scripts/sanitize sets LD_PRELOAD).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                  OUTPUT_VARIABLE SWEEP_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(_asan_dir ${SWEEP_ASAN_RUNTIME} DIRECTORY)
  add_link_options(-fsanitize=address,undefined -shared-libasan -Wl,-rpath,${_asan_dir})
endif()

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
# libpng (libpng-dev): PNG previews encoded by the core, without the OpenImageIO module.
find_package(PNG REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
# xxHash (libxxhash-dev): the checksums of dataset manifests.
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_library(FFTW3F_THREADS_LIB fftw3f_threads REQUIRED)

# Debian's OIIO target names /usr/include/opencv4, which exists only with libopencv-dev.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4$")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")

# --- Build-time spectral tables: CIE 1931 CMFs and D65 from colord-data (5 nm; the CMFs taken to
# 1 nm by Sprague interpolation, renderer/sprague.h), and the Jakob-Hanika sigmoid-polynomial
# coefficient table fitted by our own optimiser (renderer/tools).
set(SWEEP_CMF_FILE /usr/share/colord/cmf/CIE1931-2deg-XYZ.cmf CACHE FILEPATH "CIE 1931 2-degree CMF (CGATS)")
set(SWEEP_D65_FILE /usr/share/colord/illuminant/CIE-D65.sp CACHE FILEPATH "CIE D65 (CGATS)")
set(SWEEP_RGB2SPEC_RES 32 CACHE STRING "Resolution of the RGB-to-spectrum table per axis")
add_executable(spectral_tables_gen renderer/tools/spectral_tables_gen.cpp renderer/tools/cgats.cpp renderer/rgb2spec_fit.cpp
               renderer/sprague.cpp)
target_include_directories(spectral_tables_gen PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(spectral_tables_gen PRIVATE TBB::tbb)
set(SPECTRAL_TABLES_CPP ${CMAKE_BINARY_DIR}/generated/spectral_tables.cpp)
add_custom_command(
  OUTPUT ${SPECTRAL_TABLES_CPP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND spectral_tables_gen ${SWEEP_CMF_FILE} ${SWEEP_D65_FILE} ${SWEEP_RGB2SPEC_RES} ${SPECTRAL_TABLES_CPP}
  DEPENDS spectral_tables_gen ${SWEEP_CMF_FILE} ${SWEEP_D65_FILE}
  COMMENT "Fitting the RGB-to-spectrum table (${SWEEP_RGB2SPEC_RES}^3 x 3) and embedding the CIE tables")

# --- Data compiled into the library (the metal IOR tables), so that no run-time path leads back
# into the source tree.
file(GLOB SWEEP_EMBEDDED_DATA CONFIGURE_DEPENDS scenes/data/ior/*.txt)
set(EMBEDDED_DATA_CPP ${CMAKE_BINARY_DIR}/generated/embedded_data.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_DATA_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_DATA_CPP} -DROOT=${CMAKE_SOURCE_DIR}/scenes/data
          -P ${CMAKE_SOURCE_DIR}/scripts/cmake/embed_files.cmake
  DEPENDS ${SWEEP_EMBEDDED_DATA} ${CMAKE_SOURCE_DIR}/scripts/cmake/embed_files.cmake
  COMMENT "Embedding the IOR tables")

# --- The core library: every .cpp under the core folders.
file(GLOB_RECURSE SWEEP_CORE_SOURCES CONFIGURE_DEPENDS
  renderer/*.cpp camera/*.cpp integrators/*.cpp post/*.cpp study/*.cpp)
list(FILTER SWEEP_CORE_SOURCES EXCLUDE REGEX "/renderer/tools/|/renderer/oiio/")
add_library(sweep_core SHARED ${SWEEP_CORE_SOURCES} ${SPECTRAL_TABLES_CPP} ${EMBEDDED_DATA_CPP})
add_library(Sweep::core ALIAS sweep_core)
set_target_properties(sweep_core PROPERTIES OUTPUT_NAME sweep VERSION ${PROJECT_VERSION} SOVERSION ${SWEEP_SOVERSION}
  EXPORT_NAME core LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(sweep_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sweep>)
target_compile_definitions(sweep_core PUBLIC SWEEP_VERSION="${PROJECT_VERSION}" PRIVATE SWEEP_SONAME="libsweep.so.${SWEEP_SOVERSION}")
# The data folder relative to the library folder ("../share/sweep", or "../../share/sweep" for a
# multi-arch libdir): relative, so the install stays relocatable.
file(RELATIVE_PATH SWEEP_LIB_TO_DATA /${CMAKE_INSTALL_LIBDIR} /${CMAKE_INSTALL_DATADIR}/sweep)
set_property(SOURCE renderer/install_paths.cpp APPEND PROPERTY COMPILE_DEFINITIONS SWEEP_LIB_TO_DATA="${SWEEP_LIB_TO_DATA}")
# Headers of the core use json, Embree and TBB types; the rest is private.
target_link_libraries(sweep_core
  PUBLIC nlohmann_json::nlohmann_json embree TBB::tbb
  PRIVATE OpenEXR::OpenEXR tinyobjloader::tinyobjloader PkgConfig::FFTW3F ${FFTW3F_THREADS_LIB} PkgConfig::XXHASH
          PNG::PNG Threads::Threads ${CMAKE_DL_LIBS} mvec)  # mvec: glibc's vector logf (renderer/spectrum.cpp)

# OpenImageIO (every format but EXR) lives in a module loaded on first use: Debian's OIIO links
# ~260 shared libraries, which would cost every command most of a second at start-up. The core
# finds it beside itself (build tree and install tree alike: lib/).
add_library(sweep_oiio MODULE renderer/oiio/oiio_module.cpp)
target_include_directories(sweep_oiio PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(sweep_oiio PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
set_target_properties(sweep_oiio PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# --- The `sweep` executable: the CLI and the benchmarks over the core. Its RUNPATH is relative
# ($ORIGIN), so the build tree and any install prefix work, and nothing absolute is compiled in.
file(GLOB_RECURSE SWEEP_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp bench/*.cpp)
add_executable(sweep ${SWEEP_CLI_SOURCES})
target_link_libraries(sweep PRIVATE sweep_core CLI11::CLI11)
add_dependencies(sweep sweep_oiio)
set_target_properties(sweep PROPERTIES BUILD_RPATH "\$ORIGIN" INSTALL_RPATH "\$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The build tree mirrors the install tree's data folder (share/sweep: scenes and plot scripts), so
# the binary finds its data the same way in both places: relative to libsweep.so.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/sweep)
foreach(_d scenes scripts)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/sweep/${_d})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${_d} ${CMAKE_BINARY_DIR}/share/sweep/${_d} SYMBOLIC)
  endif()
endforeach()

# --- Install: bin/sweep, lib/libsweep.so + the OIIO module, headers under include/sweep, data
# under share/sweep, and a CMake package (find_package(Sweep) gives Sweep::core).
install(TARGETS sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS sweep_core EXPORT SweepTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS sweep_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY renderer camera integrators post study DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sweep
  FILES_MATCHING PATTERN "*.h" PATTERN "tools" EXCLUDE PATTERN "oiio" EXCLUDE)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sweep/scenes)
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sweep/scripts USE_SOURCE_PERMISSIONS
  PATTERN "__pycache__" EXCLUDE PATTERN "cmake" EXCLUDE)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sweep/examples)
install(EXPORT SweepTargets NAMESPACE Sweep:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sweep)
include(CMakePackageConfigHelpers)
configure_package_config_file(scripts/cmake/SweepConfig.cmake.in ${CMAKE_BINARY_DIR}/SweepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sweep)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/SweepConfigVersion.cmake COMPATIBILITY ${SWEEP_PACKAGE_COMPATIBILITY})
install(FILES ${CMAKE_BINARY_DIR}/SweepConfig.cmake ${CMAKE_BINARY_DIR}/SweepConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sweep)

# --- Tests: one Catch2 binary; every TEST_CASE becomes a ctest test. Tests tagged [heavy] get the
# ctest label "heavy" and are left out of the default run (README: ctest -L heavy runs them).
# Tests tagged [slow_sanitized] are in the default run but get the label "slow_sanitized": each
# takes one to fifteen minutes under AddressSanitizer (Monte Carlo sample counts and repeated
# renders, over code paths that other tests reach too), so CI's sanitizer stage leaves them out
# (scripts/sanitize; scripts/sanitize --all runs them as well).
enable_testing()
file(GLOB_RECURSE SWEEP_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
list(FILTER SWEEP_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")  # libFuzzer targets, below
# catch_discover_tests hands test names to CMake as a list, and a '[', ']' or ';' in a name breaks it
# (tests silently merge into one): refuse such names here rather than lose tests.
foreach(_f ${SWEEP_TEST_SOURCES})
  file(STRINGS ${_f} _bad REGEX "TEST_CASE\\(\"[^\"]*(\\[|\\]|;)")
  if(_bad)
    message(FATAL_ERROR "${_f}: a TEST_CASE name contains '[', ']' or ';', which breaks ctest discovery")
  endif()
endforeach()
add_executable(sweep_tests ${SWEEP_TEST_SOURCES})
target_link_libraries(sweep_tests PRIVATE sweep_core Catch2::Catch2WithMain OpenEXR::OpenEXR)
target_compile_definitions(sweep_tests PRIVATE SWEEP_BINARY="$<TARGET_FILE:sweep>"
  SWEEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SWEEP_BUILD_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(sweep_tests PROPERTIES BUILD_RPATH "\$ORIGIN")
add_dependencies(sweep_tests sweep)
include(Catch)
catch_discover_tests(sweep_tests TEST_SPEC "~[heavy]~[slow_sanitized]" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
catch_discover_tests(sweep_tests TEST_SPEC "[slow_sanitized]~[heavy]" PROPERTIES LABELS slow_sanitized
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
catch_discover_tests(sweep_tests TEST_SPEC "[heavy]" TEST_PREFIX "heavy: " PROPERTIES LABELS heavy
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# The Python dataset reader (python/sweep_data), by pytest; a run that collects nothing exits 5
# and fails.
add_test(NAME python_sweep_data
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# sweep dataset on a real one-node Slurm cluster (tests/slurm/dataset.sh; about a minute): skipped
# (exit 77) where Slurm is not installed (scripts/setup installs it).
add_test(NAME slurm_dataset COMMAND ${CMAKE_SOURCE_DIR}/tests/slurm/dataset.sh $<TARGET_FILE:sweep> ${CMAKE_SOURCE_DIR})
# Under the sanitizers its renders take over its 600 s (the cluster part passes): slow_sanitized.
set_tests_properties(slurm_dataset PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE LABELS slow_sanitized)

# --- The Python module `import sweep` (python/module.cpp: a thin layer over the core, like cli/),
# for /usr/bin/python3 with Debian's pybind11-dev, into build/python/ beside a link to the
# pure-Python dataset reader (python/sweep_data), so that PYTHONPATH=build/python imports both.
# Without pybind11 it is skipped (and the Python tests skip their module half).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the sweep module is built for")
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND)
  file(GLOB SWEEP_PYTHON_SOURCES CONFIGURE_DEPENDS python/*.cpp)
  pybind11_add_module(sweep_python NO_EXTRAS ${SWEEP_PYTHON_SOURCES})
  target_link_libraries(sweep_python PRIVATE sweep_core)
  # A value of the wrong type is then named with its types ("instance of type float to C++ type
  # int"), not only "Unable to cast Python instance".
  target_compile_definitions(sweep_python PRIVATE PYBIND11_DETAILED_ERROR_MESSAGES)
  add_dependencies(sweep_python sweep_oiio)
  set_target_properties(sweep_python PROPERTIES OUTPUT_NAME sweep LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
    BUILD_RPATH "\$ORIGIN/..")
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/python/sweep_data)
    file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/python/sweep_data ${CMAKE_BINARY_DIR}/python/sweep_data SYMBOLIC)
  endif()
  # Installed where Debian's /usr/bin/python3 looks under the prefix (/usr/local/lib/python3.11/
  # dist-packages is on its sys.path, as /usr/lib/python3.11/dist-packages), with a RUNPATH
  # relative to that folder, so the install stays relocatable.
  set(SWEEP_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
      "Where cmake --install puts the Python module `sweep` and the package sweep_data, relative to the prefix")
  file(RELATIVE_PATH _py_to_lib /${SWEEP_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(sweep_python PROPERTIES INSTALL_RPATH "\$ORIGIN/${_py_to_lib}")
  install(TARGETS sweep_python LIBRARY DESTINATION ${SWEEP_PYTHON_INSTALL_DIR})
  install(DIRECTORY python/sweep_data DESTINATION ${SWEEP_PYTHON_INSTALL_DIR} PATTERN "__pycache__" EXCLUDE)
  target_compile_definitions(sweep_tests PRIVATE SWEEP_PYTHON_INSTALL_DIR="${SWEEP_PYTHON_INSTALL_DIR}")
else()
  message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python module is not built")
endif()
set_tests_properties(python_sweep_data PROPERTIES ENVIRONMENT "SWEEP_BUILD_DIR=${CMAKE_BINARY_DIR}")

# The layering rule, as a test: no core file includes a CLI or bench header, and nothing under
# renderer/ includes a plugin folder.
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/scripts/cmake/check_layers.cmake)

# --- libFuzzer targets (-DSWEEP_FUZZ=ON, scripts/fuzz): one executable per tests/fuzz/fuzz_*.cpp.
if(SWEEP_FUZZ)
  file(GLOB SWEEP_FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
  foreach(_src ${SWEEP_FUZZ_SOURCES})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_link_libraries(${_name} PRIVATE sweep_core)
    target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${_name} PROPERTIES BUILD_RPATH "\$ORIGIN")
    add_dependencies(${_name} sweep_oiio)
  endforeach()
endif()
