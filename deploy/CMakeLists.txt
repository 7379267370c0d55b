# otaform::deploy: launching a deployment (the local launcher behind `otaform run`).
add_library(otaform_deploy STATIC local_launcher.cc security.cc)
add_library(otaform::deploy ALIAS otaform_deploy)
target_link_libraries(otaform_deploy PUBLIC otaform::core PRIVATE otaform::runtime otaform::idl fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json otaform_warnings)
