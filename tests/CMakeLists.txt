# One test program per module (tests/test_<module>.c, cmocka), plus the
# end-to-end CLI checks (tests/cli/*.sh). Each is picked up automatically.
if(NOT CMOCKA_FOUND)
  message(FATAL_ERROR "cmocka not found: run `make deps` (libcmocka-dev)")
endif()
file(GLOB NF_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${NF_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE netfrac_core PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "NF_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
file(GLOB NF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${NF_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:netfrac> ${CMAKE_CURRENT_SOURCE_DIR}/data)
endforeach()
# The PETSc/MPI backend (built when PETSc is found): PETSc on 1 and 2 ranks
# against CHOLMOD, direct and iterative, and the failure path.
if(NETFRAC_HAVE_PETSC AND MPIEXEC_EXECUTABLE)
  set(NF_MPI_AGREE ${CMAKE_CURRENT_SOURCE_DIR}/mpi/agree.sh)
  # direct (MUMPS): 1e-8 relative, the h_c tolerance of the case
  add_test(NAME mpi_agree_triangular_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct --set network.layers=12)
  add_test(NAME mpi_agree_square_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct
    ${CMAKE_SOURCE_DIR}/examples/square_k2k1_1e4.ini --set network.layers=12)
  add_test(NAME mpi_agree_hexagonal_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct
    --set network.lattice=hexagonal --set network.layers=8)
  # iterative (CG + GAMG, ksp_rtol 1e-10): Newton's own tolerances still
  # decide convergence, so h_c is held to the same 1e-8 (solver.hc_tol)
  add_test(NAME mpi_agree_triangular_iterative COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 iterative --set network.layers=12)
  add_test(NAME mpi_agree_square_iterative COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 iterative
    ${CMAKE_SOURCE_DIR}/examples/square_k2k1_1e4.ini --set network.layers=12)
  # options pass through (case key and command line): BoomerAMG instead of GAMG
  add_test(NAME mpi_agree_square_hypre COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 iterative
    ${CMAKE_SOURCE_DIR}/examples/square_k2k1_1e4.ini --set network.layers=10
    "--set=solver.petsc_options=-pc_type hypre" -ksp_rtol 1e-11)
  # coarse-grained: hanging nodes expand a strand over up to 16 terms
  add_test(NAME mpi_agree_coarse_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct --set network.coarse=auto
    --set network.layers=64 --set network.coarse_fine_radius=24)
  # 3D: periodic z offsets and three coordinates per node reach the backend
  add_test(NAME mpi_agree_bcc_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct --set network.lattice=bcc
    --set network.layers=8 --set network.thickness=2)
  add_test(NAME mpi_agree_diamond_direct COMMAND bash ${NF_MPI_AGREE}
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE} 1e-8 direct --set network.lattice=diamond
    --set network.layers=8)
  add_test(NAME mpi_failure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/failure.sh
    $<TARGET_FILE:netfrac> ${MPIEXEC_EXECUTABLE})
  # MPI runs share two cores with everything else: one at a time
  set_tests_properties(mpi_agree_triangular_direct mpi_agree_square_direct
    mpi_agree_hexagonal_direct mpi_agree_triangular_iterative
    mpi_agree_square_iterative mpi_agree_square_hypre mpi_agree_coarse_direct
    mpi_agree_bcc_direct mpi_agree_diamond_direct mpi_failure
    PROPERTIES RUN_SERIAL TRUE)
endif()
