# otaform::core: the laws. Pure C++17 + Eigen: no DDS, no I/O, no logging.
add_library(otaform_core STATIC
  channel_model.cc
  double_integrator.cc
  dynamics_factory.cc
  formation_agent.cc
  integrator.cc
  metrics.cc
  outcome.cc
  scenario.cc
  schedule.cc
  single_integrator.cc
  stochastic.cc
  topology.cc
  unicycle.cc
  wmac.cc
)
add_library(otaform::core ALIAS otaform_core)
target_include_directories(otaform_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(otaform_core PUBLIC Eigen3::Eigen PRIVATE otaform_warnings)
