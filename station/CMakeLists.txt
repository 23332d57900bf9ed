# The operator's side, which runs beside real hardware: the link session and its transports,
# keys, live outputs (Foxglove, PlotJuggler), recordings and replay, the browser HMI and
# stewartctl. It needs the firmware's headers and Debian's header-only CLI11, nlohmann-json
# and Boost (found by the top-level CMakeLists.txt), and never ODE, QEMU or Verilator: the
# preset `station` builds it alone.

# A child process a host tool starts (the twin, QEMU), killed and reaped when done.
add_library(stewart_process STATIC process/child_process.cpp)
target_include_directories(stewart_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_process PRIVATE stewart_warnings)

# Trajectory files, which an operator streams and the simulator reads.
add_library(stewart_trajectory STATIC trajectory/trajectory.cpp)
target_include_directories(stewart_trajectory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_trajectory PUBLIC stewart_firmware PRIVATE stewart_warnings)

# The program conventions every host program shares (cli/), header only.
add_library(stewart_cli INTERFACE)
target_include_directories(stewart_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_cli INTERFACE CLI11::CLI11)

# The link (link/) and what is served from it live (live/).
add_library(stewart_station STATIC link/link_transport.cpp link/link_session.cpp link/platform_link.cpp link/arrival.cpp link/telemetry_view.cpp
            link/param_client.cpp link/key_store.cpp link/twin_process.cpp link/stream_feeder.cpp
            live/plotjuggler.cpp live/foxglove_protocol.cpp live/foxglove_messages.cpp live/foxglove_server.cpp
            live/live_outputs.cpp)
target_include_directories(stewart_station PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_station PUBLIC stewart_firmware stewart_process stewart_trajectory stewart_bsp_posix nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers Threads::Threads stewart_warnings)

# The workspace queries as the tools show them (workspace/): the firmware's check in words,
# reaches and slices.
add_library(stewart_workspace STATIC workspace/workspace_view.cpp)
target_include_directories(stewart_workspace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_workspace PUBLIC stewart_firmware nlohmann_json::nlohmann_json PRIVATE stewart_warnings)

# Motion from the world (motion/): earthquake records, sea states and vehicle cues fitted into
# the workspace as trajectories to stream, and their summaries and series as the tools show them.
add_library(stewart_motion STATIC motion/record_csv.cpp motion/motion_plan.cpp motion/earthquake.cpp motion/sea_state.cpp motion/washout.cpp
            motion/motion_report.cpp motion/live_cues.cpp)
target_include_directories(stewart_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_motion PUBLIC stewart_firmware stewart_workspace nlohmann_json::nlohmann_json PRIVATE stewart_cli stewart_warnings)

# Recordings (MCAP) and their replay.
add_library(stewart_record STATIC record/mcap_writer.cpp record/mcap_reader.cpp record/link_recorder.cpp record/recorded_telemetry.cpp
            record/replay_transport.cpp)
target_include_directories(stewart_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_record PUBLIC stewart_firmware stewart_station PRIVATE stewart_warnings)

# One platform, many programs: who is in control, and the shared session serve offers this
# machine's programs (shared/).
add_library(stewart_shared STATIC shared/control_arbiter.cpp shared/shared_link.cpp)
target_include_directories(stewart_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_shared PUBLIC stewart_station PRIVATE stewart_warnings)

# stewartctl serve: the browser HMI (its page in hmi/web, its libraries from npm there).
add_library(stewart_hmi STATIC hmi/hmi_server.cpp hmi/hmi_requests.cpp hmi/hmi_tables.cpp
            hmi/recordings.cpp hmi/hmi_bridge.cpp hmi/hmi_motion.cpp)
target_include_directories(stewart_hmi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_hmi PUBLIC stewart_shared stewart_workspace stewart_motion stewart_station stewart_record stewart_trajectory Boost::headers Threads::Threads
                      PRIVATE stewart_warnings)
target_compile_definitions(stewart_hmi PUBLIC STEWART_HMI_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/hmi/web")

# stewartctl: its options and connection (ctl.hpp, connection.cpp, common.cpp), its verbs a
# family per file, and main.cpp, which declares the command line.
add_executable(stewartctl stewartctl/main.cpp stewartctl/connection.cpp stewartctl/common.cpp
               stewartctl/verbs_status.cpp stewartctl/verbs_motion.cpp stewartctl/verbs_plugin.cpp
               stewartctl/verbs_param.cpp stewartctl/verbs_keys.cpp stewartctl/verbs_recording.cpp
               stewartctl/verbs_serve.cpp stewartctl/verbs_world.cpp stewartctl/verbs_live.cpp)
target_link_libraries(stewartctl PRIVATE stewart_hmi stewart_motion stewart_workspace stewart_station stewart_record stewart_trajectory stewart_bsp_posix
                      stewart_cli stewart_warnings)

# An offboard controller in C++ on the library (examples/offboard_pd.cpp), and its round trip.
add_executable(offboard_pd examples/offboard_pd.cpp)
target_link_libraries(offboard_pd PRIVATE stewart_station stewart_cli stewart_warnings)
