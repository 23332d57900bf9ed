# The board shells. Each target builds the shell of its board; the host shell (SIL) comes
# with the simulator.
if(STEWART_TARGET STREQUAL "zynq")
  add_subdirectory(zynq)
elseif(STEWART_TARGET STREQUAL "myrio")
  add_subdirectory(myrio)
endif()
