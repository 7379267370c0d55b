add_executable(otaform_deploy_tests compose_file_test.cc role_set_test.cc shm_cleanup_test.cc
                                    start_gap_test.cc)
target_link_libraries(otaform_deploy_tests PRIVATE otaform::deploy GTest::gtest_main otaform_warnings)
gtest_discover_tests(otaform_deploy_tests)

# The Kubernetes example of docs/deployment.md, a file of `otaform compose` and the cluster
# sweep examples (docs/kubernetes/sweep-job.yaml, docs/slurm/sweep.sbatch): they parse and have
# the structure they need, and docker-compose finds the compose file valid
# (tests/deploy/check_manifests.py; no engine, no cluster).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  set(compose_dir ${CMAKE_CURRENT_BINARY_DIR}/compose_manifest)
  add_test(NAME deploy_manifests COMMAND sh -c
    "rm -rf '${compose_dir}' && '$<TARGET_FILE:otaform>' compose '${PROJECT_SOURCE_DIR}/scenarios/paper.json' --hosts 'orchestrator,channel;agents=0-2;agents=3-5' --out '${compose_dir}' >/dev/null && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/check_manifests.py' '${PROJECT_SOURCE_DIR}/docs/kubernetes/otaform.yaml' '${compose_dir}/compose.yaml' orchestrator-channel,agents-0-2,agents-3-5 '${PROJECT_SOURCE_DIR}/docs/kubernetes/sweep-job.yaml' '${PROJECT_SOURCE_DIR}/docs/slurm/sweep.sbatch'")
  set_tests_properties(deploy_manifests PROPERTIES TIMEOUT 60)
endif()
