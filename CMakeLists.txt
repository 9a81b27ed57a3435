cmake_minimum_required(VERSION 3.18)
project(netfrac VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON) # POSIX: mkstemp, rename, clock_gettime
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2 -g")
add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)

find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# GSL: the nonlinear least squares of fit-strand and identify (libgsl-dev).
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
find_package(OpenMP)
# PETSc/MPI backend (solver.backend = petsc): optional, on when pkg-config
# finds PETSc (Debian: petsc-dev). -DNETFRAC_PETSC=OFF builds without it.
option(NETFRAC_PETSC "build the PETSc/MPI backend if PETSc is found" ON)
if(NETFRAC_PETSC)
  pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
  if(PETSC_FOUND)
    find_package(MPI COMPONENTS C)
  endif()
endif()
# Debian ships no CMake or pkg-config file for CHOLMOD: find it by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

add_library(netfrac_core STATIC
  # base
  src/base/status.c
  src/base/clock.c
  src/base/atomic_file.c
  src/base/memory.c
  src/base/text.c
  # law
  src/law/mfjc.c
  src/law/strand.c
  src/law/law_mfjc.c
  src/law/law_linear.c
  src/law/law_table.c
  src/law/measured.c
  # geom
  src/geom/network.c
  src/geom/kind.c
  src/geom/sample_steps.c
  src/geom/lattice3d.c
  src/geom/lattice.c
  src/geom/lattice2d.c
  src/geom/coarse_tree.c
  src/geom/coarse.c
  src/geom/coarse3d.c
  src/geom/sample.c
  src/geom/unitcell.c
  # solve
  src/solve/assembly.c
  src/solve/linsolve.c
  src/solve/backend_cholmod.c
  src/solve/petsc_options.c
  src/solve/petsc_runtime.c
  src/solve/petsc_backend.c
  src/solve/newton.c
  src/solve/saddle.c
  # protocol
  src/protocol/loading.c
  src/protocol/checkpoint.c
  src/protocol/puretest.c
  src/protocol/decay.c
  # app
  src/app/config_keys.c
  src/app/config.c
  src/app/config_validate.c
  src/app/config_echo.c
  src/app/io.c
  src/app/outset.c
  src/app/results.c
  src/app/results_blocks.c
  src/app/decay_output.c
  src/app/plot_device.c
  src/app/plot.c
  src/app/lammps.c
  # study
  src/study/lsq.c
  src/study/strandfit.c
  src/study/identify.c
  src/study/predict.c
  src/study/fit.c
  src/study/converge.c
  src/study/converge_output.c
  src/study/sweep_spec.c
  src/study/sweep_store.c
  src/study/sweep_pool.c
  src/study/figures.c
)
target_include_directories(netfrac_core PUBLIC include PRIVATE src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(netfrac_core PUBLIC PkgConfig::INIH PkgConfig::CJSON PkgConfig::PLPLOT
  PkgConfig::GSL PkgConfig::LAPACK
  ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${CMAKE_DL_LIBS} m)
if(OpenMP_C_FOUND)
  target_link_libraries(netfrac_core PUBLIC OpenMP::OpenMP_C)
endif()
if(PETSC_FOUND AND MPI_C_FOUND)
  target_compile_definitions(netfrac_core PRIVATE NF_HAVE_PETSC=1)
  target_link_libraries(netfrac_core PUBLIC PkgConfig::PETSC MPI::MPI_C)
  set(NETFRAC_HAVE_PETSC ON)
  message(STATUS "netfrac: PETSc ${PETSC_VERSION} backend on")
else()
  set(NETFRAC_HAVE_PETSC OFF)
  message(STATUS "netfrac: PETSc not found, backend off (solver.backend = cholmod only)")
endif()

add_executable(netfrac
  src/cli/main.c
  src/cli/args.c
  src/cli/runtest.c
  src/cli/lab.c
  src/cli/cmd_run.c
  src/cli/cmd_strand.c
  src/cli/cmd_decay.c
  src/cli/cmd_sweep.c
  src/cli/cmd_converge.c
  src/cli/cmd_fit.c
  src/cli/cmd_figures.c
  src/cli/cmd_export.c
  src/cli/cmd_fit_strand.c
  src/cli/cmd_identify.c
  src/cli/cmd_predict.c
  src/cli/cmd_keys.c
)
target_link_libraries(netfrac PRIVATE netfrac_core)
set_target_properties(netfrac PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Benchmarks (not run by the test suite): bench/*.c, one program each.
file(GLOB NF_BENCHES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.c)
foreach(src ${NF_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE netfrac_core)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
# bench_factor measures DGEMM beside the factorisation: the BLAS CHOLMOD calls
target_link_libraries(bench_factor PRIVATE blas)

# Fuzz targets (libFuzzer; clang only): fuzz/fuzz_*.c, one parser each. `make fuzz`
# configures build-fuzz with clang, -DNETFRAC_FUZZ=ON and the sanitizers.
option(NETFRAC_FUZZ "build the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(NETFRAC_FUZZ)
  file(GLOB NF_FUZZERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.c)
  foreach(src ${NF_FUZZERS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE netfrac_core)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
endif()
