# Unit tests of otaform::core, one file per core source (plus the cross-cutting determinism test).
add_executable(otaform_core_tests
  channel_model_test.cc
  determinism_test.cc
  double_integrator_test.cc
  dynamics_factory_test.cc
  formation_agent_test.cc
  integrator_test.cc
  metrics_test.cc
  outcome_test.cc
  random_stream_test.cc
  schedule_test.cc
  single_integrator_test.cc
  stochastic_test.cc
  topology_test.cc
  unicycle_test.cc
  wmac_test.cc
)
target_link_libraries(otaform_core_tests PRIVATE otaform::core GTest::gtest_main otaform_warnings)
gtest_discover_tests(otaform_core_tests)
