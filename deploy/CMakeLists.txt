# otaform::deploy: launching a deployment (the launcher behind `otaform run` and `otaform host`)
# and setting up its DDS Security.
add_library(otaform_deploy STATIC compose_file.cc local_launcher.cc role_set.cc security.cc shm_cleanup.cc)
add_library(otaform::deploy ALIAS otaform_deploy)
target_link_libraries(otaform_deploy PUBLIC otaform::core PRIVATE otaform::output otaform::runtime otaform::idl fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json otaform_warnings)
