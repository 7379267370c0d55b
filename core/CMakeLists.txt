# otaform::core: the laws. Pure C++17 + Eigen: no DDS, no I/O, no logging.
add_library(otaform_core STATIC
  car_like.cc
  channel_model.cc
  channel_round.cc
  convex_hull.cc
  differential_drive.cc
  double_integrator.cc
  duplex.cc
  dynamics_factory.cc
  fading.cc
  formation_agent.cc
  gilbert_elliott.cc
  impairments.cc
  integrator.cc
  metrics.cc
  modulation.cc
  noise_floor.cc
  outcome.cc
  scenario.cc
  schedule.cc
  single_integrator.cc
  stochastic.cc
  swarm_run.cc
  theory.cc
  theory_step_response.cc
  timeline_channel.cc
  topology.cc
  unicycle.cc
  velocity_command.cc
  wmac.cc
)
add_library(otaform::core ALIAS otaform_core)
target_include_directories(otaform_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(otaform_core PUBLIC Eigen3::Eigen PRIVATE Threads::Threads otaform_warnings)
