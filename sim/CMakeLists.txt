# otaform::sim: the in-process reference simulator.
add_library(otaform_sim STATIC simulator.cc)
add_library(otaform::sim ALIAS otaform_sim)
target_link_libraries(otaform_sim PUBLIC otaform::core otaform::output
  PRIVATE otaform_warnings)
