# Everything that only exists on the host: scenarios, the simulator (later) and the apps.
add_library(stewart_scenarios STATIC scenarios/trajectory.cpp)
target_include_directories(stewart_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_scenarios PUBLIC stewart_firmware PRIVATE stewart_warnings)

add_executable(stewart_model apps/stewart_model.cpp)
target_include_directories(stewart_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_model PRIVATE stewart_scenarios stewart_firmware stewart_warnings)

add_executable(stewart_docs apps/stewart_docs.cpp)
target_link_libraries(stewart_docs PRIVATE stewart_firmware stewart_warnings)
