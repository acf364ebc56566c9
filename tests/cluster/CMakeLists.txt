# A real single-node SLURM cluster runs the job array of docs/cli.md#slurm (cluster/slurm_array.sh) on the
# smoke study; skipped (exit 77) where SLURM cannot start (not root, packages missing).
# `ctest --preset ci -L cluster` runs it alone.
if(TARGET needlesteer)
  add_test(NAME cluster.SlurmJobArrayMergesToASingleRun
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh" "$<TARGET_FILE:needlesteer>" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cluster.SlurmJobArrayMergesToASingleRun PROPERTIES
                       LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 400)
endif()
