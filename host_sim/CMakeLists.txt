# Everything that only exists on the host: scenarios, the simulator (later) and the apps.
add_library(stewart_scenarios STATIC scenarios/trajectory.cpp scenarios/random_trajectory.cpp)
target_include_directories(stewart_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_scenarios PUBLIC stewart_firmware PRIVATE stewart_warnings)

# The ODE plant and its devices (Debian's libode-dev, double precision).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
add_library(stewart_plant STATIC plant/ode_plant.cpp)
target_include_directories(stewart_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_plant PUBLIC stewart_firmware PkgConfig::ODE PRIVATE stewart_warnings)

add_library(stewart_devices STATIC devices/sensors.cpp)
target_include_directories(stewart_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_devices PUBLIC stewart_plant PRIVATE stewart_warnings)

# A child process the host tools start (QEMU, the twin), killed and reaped when done.
add_library(stewart_process STATIC pil/child_process.cpp)
target_include_directories(stewart_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_process PRIVATE stewart_warnings)

# Software in the loop: the firmware through bsp/host against the plant and devices. The
# allocation counter replaces operator new in whatever links this library.
add_library(stewart_sil STATIC sil/sil_run.cpp sil/fault_spec.cpp sil/ideal_spec.cpp sil/alloc_counter.cpp
            sil/realtime_twin.cpp
            pil/qemu_process.cpp pil/qemu_user_udp.cpp pil/qemu_target.cpp)
target_include_directories(stewart_sil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_sil PUBLIC stewart_process stewart_record stewart_devices stewart_bsp_host stewart_bsp_posix stewart_scenarios
                      stewart_firmware stewart_rtl PRIVATE stewart_warnings)

find_package(Threads REQUIRED)

# The fabric fast loop's RTL (bsp/zynq/pl/pl_fastloop.v) Verilated into the host build:
# stewart_sim --fastloop rtl steps it in place of the C++ fast step, and tests/pl checks
# it against that step bit for bit. Verilator is Debian's (toolchain/deps.sh).
find_package(verilator REQUIRED HINTS /usr/share/verilator)
add_library(stewart_rtl STATIC rtl/pl_fastloop_model.cpp)
target_include_directories(stewart_rtl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_rtl PUBLIC stewart_firmware)
verilate(stewart_rtl SOURCES ${PROJECT_SOURCE_DIR}/bsp/zynq/pl/pl_fastloop.v
         INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/bsp/zynq/pl TOP_MODULE pl_fastloop
         VERILATOR_ARGS -Wall -O2)

# The operator's side of the link (stewartctl): transports, the session, what is shown.
# CLI11 and nlohmann-json are Debian's header-only packages.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# Boost.Beast (Debian's libboost-dev, header-only) serves the Foxglove WebSocket.
find_package(Boost 1.74 REQUIRED)
add_library(stewart_station STATIC station/link_transport.cpp station/link_session.cpp station/telemetry_view.cpp
            station/param_client.cpp station/key_store.cpp station/plotjuggler.cpp station/twin_process.cpp
            station/foxglove_protocol.cpp station/foxglove_messages.cpp station/foxglove_server.cpp
            station/live_outputs.cpp station/stream_feeder.cpp)
target_include_directories(stewart_station PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_station PUBLIC stewart_firmware stewart_process stewart_scenarios nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers Threads::Threads stewart_warnings)

# Recordings (MCAP) and their replay, for the host tools.
add_library(stewart_record STATIC record/mcap_writer.cpp record/mcap_reader.cpp record/link_recorder.cpp
            record/replay_transport.cpp)
target_include_directories(stewart_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_record PUBLIC stewart_firmware stewart_station PRIVATE stewart_warnings)

# stewartctl serve: the browser HMI (its page in hmi/web, its libraries from npm there)
add_library(stewart_hmi STATIC hmi/hmi_server.cpp hmi/hmi_requests.cpp hmi/hmi_tables.cpp hmi/hmi_bridge.cpp)
target_include_directories(stewart_hmi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_hmi PUBLIC stewart_station stewart_record stewart_scenarios Boost::headers Threads::Threads
                      PRIVATE stewart_warnings)
target_compile_definitions(stewart_hmi PUBLIC STEWART_HMI_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/hmi/web")

add_executable(stewartctl apps/stewartctl.cpp)
target_include_directories(stewartctl PRIVATE ${CMAKE_SOURCE_DIR}/bsp/common)
target_link_libraries(stewartctl PRIVATE stewart_hmi stewart_station stewart_record stewart_scenarios CLI11::CLI11 stewart_warnings)

add_executable(stewart_sim apps/stewart_sim.cpp)
target_link_libraries(stewart_sim PRIVATE stewart_sil CLI11::CLI11 stewart_warnings)

add_executable(stewart_soak apps/stewart_soak.cpp)
target_link_libraries(stewart_soak PRIVATE stewart_sil CLI11::CLI11 nlohmann_json::nlohmann_json stewart_warnings
                      Threads::Threads)

add_executable(stewart_model apps/stewart_model.cpp)
target_include_directories(stewart_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_model PRIVATE stewart_scenarios stewart_station stewart_firmware CLI11::CLI11 stewart_warnings)

add_executable(stewart_docs apps/stewart_docs.cpp)
target_include_directories(stewart_docs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_docs PRIVATE stewart_firmware CLI11::CLI11 stewart_warnings)

# stewart_campaign (tools/campaign) beside the programs it runs: this build's stewart_sim.
file(GENERATE OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/stewart_campaign
     CONTENT "#!/bin/sh\n# Generated by CMake: tools/campaign/stewart_campaign.py with this build's stewart_sim.\nSTEWART_SIM=\"\${STEWART_SIM:-${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/stewart_sim}\" exec /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/campaign/stewart_campaign.py \"$@\"\n"
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
