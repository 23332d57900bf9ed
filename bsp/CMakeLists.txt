# The board shells. Each target builds the shell of its board; the host builds the SIL
# shell the simulator drives.
if(STEWART_TARGET STREQUAL "host")
  add_library(stewart_bsp_host STATIC host/host_shell.cpp)
  target_include_directories(stewart_bsp_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
  target_link_libraries(stewart_bsp_host PUBLIC stewart_firmware PRIVATE stewart_warnings)
  # The myRIO shell's POSIX parts (UDP link, parameter file, key file), which the host's
  # real-time twin serves its link with, exactly as the board does.
  add_library(stewart_bsp_posix STATIC myrio/udp.cpp myrio/param_file.cpp)
  target_include_directories(stewart_bsp_posix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/myrio ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_link_libraries(stewart_bsp_posix PUBLIC stewart_firmware PRIVATE stewart_warnings)
elseif(STEWART_TARGET STREQUAL "zynq")
  add_subdirectory(zynq)
elseif(STEWART_TARGET STREQUAL "myrio")
  add_subdirectory(myrio)
endif()
