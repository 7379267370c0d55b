# System tests: real processes over real Fast DDS. Each test picks its own DDS domain so that
# ctest -j can run them side by side (dds_* tests use domains 170..179).

# Wire layer (idl/): dds_echo is the helper process the test starts.
add_executable(dds_echo dds_echo.cc)
target_link_libraries(dds_echo PRIVATE otaform::idl CLI11::CLI11 otaform_warnings)
# shm_leftovers.cc (as in every system-test executable): what its processes left in /dev/shm goes
# when it ends (the handshake case's dds_echo once left its 3 port files, under ctest -j2 beside a
# CPU hog).
add_executable(dds_wire_test dds_wire_test.cc shm_leftovers.cc)
target_link_libraries(dds_wire_test PRIVATE GTest::gtest_main otaform::deploy otaform_warnings)
target_compile_definitions(dds_wire_test PRIVATE DDS_ECHO_PATH="$<TARGET_FILE:dds_echo>")
add_dependencies(dds_wire_test dds_echo)
gtest_discover_tests(dds_wire_test NO_PRETTY_VALUES PROPERTIES TIMEOUT 120 LABELS system)

# Wire layer in one process: every message type through real DDS (the checks that need no
# domain: tests/idl). One ctest entry (not one per case): its cases share domain 176 and must not
# run side by side.
add_executable(dds_convert_test dds_convert_test.cc shm_leftovers.cc)
target_link_libraries(dds_convert_test PRIVATE otaform::idl otaform::deploy GTest::gtest_main
                                               otaform_warnings)
add_test(NAME dds_convert_test COMMAND dds_convert_test)
set_tests_properties(dds_convert_test PROPERTIES TIMEOUT 60 LABELS system)

# Distributed runtime: the real otaform, otaform-orchestrator, otaform-channel and otaform-agent
# processes over Fast DDS (runtime_test.cc). Each case uses its own domain: 140..149, 151, 190,
# 192, 219, 223, 224, 228, 229.
add_executable(rogue_publisher rogue_publisher.cc)
target_link_libraries(rogue_publisher PRIVATE otaform::idl CLI11::CLI11 otaform_warnings)
# A test executable that drives the real otaform binaries: <name>.cc, OTAFORM_BIN_DIR and
# RUNTIME_SCENARIO_DIR defined, rebuilt with the processes, discovered with TEST_PREFIX; with
# ONE_PROCESS a single ctest entry PREFIX runs every case in one process (cases that share a
# deployment set up once per process).
# RESOURCE_LOCK: ctest runs no two tests holding the same lock at once.
#   otaform_process_test(NAME PREFIX TIMEOUT LABEL [RUN_SERIAL] [ONE_PROCESS] [DEFINES ...]
#                        [DEPENDS ...] [RESOURCE_LOCK ...])
function(otaform_process_test name prefix timeout label)
  cmake_parse_arguments(ARG "RUN_SERIAL;ONE_PROCESS" "" "DEFINES;DEPENDS;RESOURCE_LOCK" ${ARGN})
  # shm_leftovers.cc: what the test's processes left in /dev/shm goes when it ends.
  add_executable(${name} ${name}.cc shm_leftovers.cc)
  target_link_libraries(${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                        otaform::deploy otaform_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # e.g. bench/scale_scenario.h
  target_compile_definitions(${name} PRIVATE
    OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
    RUNTIME_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
    ${ARG_DEFINES})
  add_dependencies(${name} otaform otaform-agent otaform-channel otaform-orchestrator
                   ${ARG_DEPENDS})
  set(serial)
  if(ARG_RUN_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  if(ARG_RESOURCE_LOCK)
    list(APPEND serial RESOURCE_LOCK "${ARG_RESOURCE_LOCK}")
  endif()
  if(ARG_ONE_PROCESS)
    add_test(NAME ${prefix} COMMAND ${name})
    set_tests_properties(${prefix} PROPERTIES TIMEOUT ${timeout} LABELS "${label}" ${serial})
  else()
    gtest_discover_tests(${name} TEST_PREFIX ${prefix}. NO_PRETTY_VALUES
                         PROPERTIES TIMEOUT ${timeout} LABELS "${label}" ${serial})
  endif()
endfunction()

otaform_process_test(runtime_test runtime 60 system DEPENDS rogue_publisher)

# Channel models in the distributed runtime (runtime_channel_test.cc): sim/run agreement under
# every channel family, node-to-node under dropout and timelines. Domains 120..129.
otaform_process_test(runtime_channel_test runtime_channel 120 system DEFINES
  RUNTIME_CHANNEL_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/runtime_channel_scenarios")

# Runtime injection (runtime_inject_test.cc): `otaform inject` into a paced `otaform run`, the
# round the metrics name, the replay in the simulator, refusals. Domains 150..159. One process:
# its cases check one shared 10 s deployment.
otaform_process_test(runtime_inject_test runtime_inject 180 system ONE_PROCESS DEPENDS rogue_publisher)

# Every ready scenario of scenarios/ under `otaform run` against `otaform sim`
# (ready_scenarios_test.cc). One case per file, domains 100..119.
otaform_process_test(ready_scenarios_test ready 180 system DEFINES
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# A sweep in shards (sweep_shards_test.cc): four `otaform sweep --shard I/N` processes merged
# equal the whole sweep byte for byte. No DDS domain.
otaform_process_test(sweep_shards_test sweep_shards 240 system DEFINES
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# Scale (runtime_scale_test.cc): n = 25, 50, 100 agent processes against the simulator, n = 100
# in 4 processes of 25, and n = 1000 in 40 processes of 25 on four network-namespace hosts (needs
# root, else it skips). Label `long` only, not `system` (unit tests alone are
# `ctest -LE 'system|long'`): not in the CI suite; run with OTAFORM_TEST_ARGS="-L long"
# tools/test.sh, or one case: ctest -R ScaleMultihost --output-on-failure -V. Domains 90..99.
otaform_process_test(runtime_scale_test scale 1200 long RUN_SERIAL)

# Chaos (runtime_chaos_test.cc): 12 agents over three network-namespace hosts, 100 s at real time
# under a seeded schedule of overlapping faults (kills, restarts at once, a replacement that dies,
# the channel killed with an agent, SIGSTOP, a 3 s network cut), deadline and lockstep. Label
# `long`: ctest -R chaos --output-on-failure; OTAFORM_CHAOS_SEED picks the schedule. Domains 88, 89.
otaform_process_test(runtime_chaos_test chaos 900 long RUN_SERIAL)

# DDS Security (runtime_security_test.cc): `otaform security init`, a secured deployment against
# the simulator with an unauthenticated rogue on the domain, an insider speaking for another
# agent, access control of channel commands. Domains 130..139.
# Lock cpu_heavy: the secured tests one at a time. (Beside the container builds, which now run
# alone, a secured late joiner got no keys from the channel in 25 s: 2 of 6 suite runs beside a
# CPU hog.)
otaform_process_test(runtime_security_test runtime_security 120 system DEPENDS rogue_publisher
  RESOURCE_LOCK cpu_heavy)

# Several hosts (runtime_multihost_test.cc): network namespaces joined by veths stand in for hosts,
# `otaform host` runs each host's roles over transport udp. Needs root (CAP_NET_ADMIN +
# CAP_SYS_ADMIN), else the cases skip. Domains 160..169.
otaform_process_test(runtime_multihost_test runtime_multihost 60 system)

# Output failures (output_failure_test.cc): a full disk (a small tmpfs; needs root, else the cases
# skip) ends `otaform sim` and `otaform run` with an error naming the file; the output estimate and
# its refusals up front. Domains 180, 187.
otaform_process_test(output_failure_test output_failure 120 system DEFINES
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# The deadline clock (runtime_deadline_test.cc): a SIGSTOPped agent misses its slots while the
# clock goes on, a clock too fast for the machine; the simulator replays DIR/scenario.json bit for
# bit. Domains 200..209.
otaform_process_test(runtime_deadline_test runtime_deadline 120 system)

# Lost agents that come back (runtime_rejoin_test.cc): a paced run waits for a killed agent and,
# with `otaform host --rejoin`, equals the uninterrupted run; a deadline run takes it back with the
# state it rejoined with and the simulator replays it; an unneeded rejoin is refused; a process
# restarted at once waits for the lease; overlapping faults. Domains 210..214, 220, 225..227.
otaform_process_test(runtime_rejoin_test runtime_rejoin 150 system)

# Hostile channel commands (runtime_hostile_inject_test.cc): refused with their reasons while a
# paced deployment runs on; it then matches the simulator. Domain 186.
otaform_process_test(runtime_hostile_inject_test runtime_hostile_inject 120 system)

# Hostile scenario files (hostile_scenario_test.cc): `otaform sim` refuses each with exit 2 and a
# message naming the field and the limit, writing nothing; a FIFO and /dev/zero are refused at
# once; a label with a command substitution runs without running it. No DDS.
otaform_process_test(hostile_scenario_test hostile_scenario 60 system DEFINES
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# Discovery through a discovery server (runtime_discovery_test.cc): the orchestrator serving, a
# `fastdds discovery` server named by ROS_DISCOVERY_SERVER, clients without their server.
# Domains 170, 178, 179.
otaform_process_test(runtime_discovery_test runtime_discovery 60 system)

# A user's Fast DDS XML profile under otaform's QoS (participant_profile_test.cc): one process,
# one participant on domain 177.
add_executable(participant_profile_test participant_profile_test.cc shm_leftovers.cc)
target_link_libraries(participant_profile_test PRIVATE otaform::idl otaform::deploy
                                                       GTest::gtest_main otaform_warnings)
add_test(NAME participant_profile_test COMMAND participant_profile_test)
set_tests_properties(participant_profile_test PROPERTIES TIMEOUT 60 LABELS system)

# Several deployments on one domain (runtime_deployments_test.cc): deployment ids keep their
# samples apart; a second orchestrator or a stray agent is refused naming who came first, and the
# first deployment runs on as the simulator does; a second run into a running one's output
# directory is refused. Domains 193..199.
otaform_process_test(runtime_deployments_test runtime_deployments 120 system DEFINES
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# MCAP recordings (runtime_mcap_test.cc): read back with the official MCAP library (@mcap/core
# from npm, pinned in tests/mcap/package-lock.json, `npm ci` into the build directory on the first
# run) and compared with the CSVs; a deployment's recording equals the simulator's byte for byte;
# a recording cut short reads up to its last complete record; zstd chunks (read with fzstd); the
# Foxglove layout of docs/foxglove/ names only what a recording has. Needs node and npm
# (tools/setup.sh). Domain 215.
otaform_process_test(runtime_mcap_test runtime_mcap 300 system ONE_PROCESS DEFINES
  MCAP_READER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests/mcap"
  MCAP_READER_DIR="${CMAKE_BINARY_DIR}/mcap_reader" OTAFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The live view (runtime_live_test.cc): `otaform sim --live` and `otaform run --live` watched by
# Foxglove's own client (@foxglove/ws-protocol over ws, pinned in tests/live/package-lock.json,
# `npm ci` into the build directory on the first run) and compared with the CSVs; an injection
# on /events; a port in use refused before anything runs. Needs node and npm. Domain 216.
otaform_process_test(runtime_live_test runtime_live 300 system ONE_PROCESS DEFINES
  LIVE_CLIENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests/live"
  LIVE_CLIENT_DIR="${CMAKE_BINARY_DIR}/live_client")

# Containers (runtime_containers_test.cc): the image of tools/image.sh built from this build
# folder, `otaform compose` files run by podman-compose (three containers against the simulator,
# discovery through the server only on a network that drops multicast, an injection from another
# container, a killed container in a deadline run) and by docker-compose against a dockerd the
# test starts and stops itself (three containers against the simulator). Labels containers and
# system; fails, saying why, without podman, podman-compose, nft, dockerd or docker-compose
# (tools/setup.sh) or when dockerd does not start. Domains 181..189. RUN_SERIAL: building the
# images and starting dockerd starve whatever runs beside them; beside a CPU hog, late joiners of
# other tests' deployments (a secured inject, an inject into a 10 s paced run) were not matched
# in time in 3 of 7 suite runs.
otaform_process_test(runtime_containers_test runtime_containers 400 "containers;system" ONE_PROCESS
  RUN_SERIAL DEFINES OTAFORM_BUILD_DIR="${PROJECT_BINARY_DIR}"
  OTAFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ROS 2-shaped topics against a second DDS vendor (runtime_ros2_test.cc, docs/ros2.md): ros2_peer
# is a ROS 2 peer written in C against Eclipse Cyclone DDS, from otaform's own
# idl/ros2/ros2_types.idl compiled by Cyclone's idlc. It logs the poses, references and the
# formation of a `--ros2` run and every endpoint on the domain, and plays a kinematic robot for
# an agent on `--ros2-odometry`; the test checks the run's files against what it received and
# sent. Needs cyclonedds-dev and cyclonedds-tools (tools/setup.sh). Domains 217, 218; one
# process: its cases run one after the other.
enable_language(C)
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET ros2_peer_types FILES ${OTAFORM_ROS2_IDL} DEFAULT_EXTENSIBILITY final)
add_executable(ros2_peer ros2_peer.c)
target_link_libraries(ros2_peer PRIVATE ros2_peer_types CycloneDDS::ddsc m)
# ros2_raw (Fast DDS, no layout: the serialized payloads as they came) captures a run's samples
# and plays a robot with bytes encoded by tests/ros2wire/ros2_wire.cjs (Foxglove's
# rosmsg2-serialization with the official ROS 2 definitions, pinned in its package-lock.json,
# `npm ci` into the build folder on the first run), which decodes the capture. Domain 231.
add_executable(ros2_raw ros2_raw.cc)
target_link_libraries(ros2_raw PRIVATE fastrtps CLI11::CLI11 otaform_warnings)
otaform_process_test(runtime_ros2_test runtime_ros2 300 system ONE_PROCESS DEPENDS ros2_peer
  ros2_raw DEFINES ROS2_PEER_PATH="$<TARGET_FILE:ros2_peer>" ROS2_RAW_PATH="$<TARGET_FILE:ros2_raw>"
  ROS2_WIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests/ros2wire"
  ROS2_WIRE_DIR="${CMAKE_BINARY_DIR}/ros2_wire")
