# The board shells. Each target builds the shell of its board; the host builds the SIL
# shell the simulator drives.
if(STEWART_TARGET STREQUAL "host")
  add_library(stewart_bsp_host STATIC host/host_shell.cpp)
  target_include_directories(stewart_bsp_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
  target_link_libraries(stewart_bsp_host PUBLIC stewart_firmware PRIVATE stewart_warnings)
  # What a POSIX shell of the firmware needs (posix/: the UDP link, the parameter file, the
  # key file, a random salt): the myRIO's shell, the host's real-time twin (which serves its
  # link exactly as the board does) and the station's key handling share it.
  add_library(stewart_bsp_posix STATIC posix/udp.cpp posix/param_file.cpp)
  target_include_directories(stewart_bsp_posix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/posix)
  target_link_libraries(stewart_bsp_posix PUBLIC stewart_firmware PRIVATE stewart_warnings)
elseif(STEWART_TARGET STREQUAL "zynq")
  add_subdirectory(zynq)
elseif(STEWART_TARGET STREQUAL "myrio")
  add_subdirectory(myrio)
endif()
