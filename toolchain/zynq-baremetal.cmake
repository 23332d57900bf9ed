# Bare-metal Zynq-7000 (Cortex-A9, NEON, hard-float EABI): arm-none-eabi with newlib-nano,
# no exceptions, no RTTI, no heap. The image runs from DDR at 0x00100000 (bsp/zynq/zynq.ld).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(STEWART_TARGET "zynq" CACHE STRING "" FORCE)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code yet at that point

# -mno-unaligned-access: with the MMU off all memory is strongly ordered and an unaligned
# access faults.
set(_cpu "-mcpu=cortex-a9 -mfpu=neon -mfloat-abi=hard -mno-unaligned-access -ffunction-sections -fdata-sections")
# -fcallgraph-info=su: each object's call graph with stack usage (.ci files beside the
# objects), from which tools/image_budget.py bounds the stacks the linker script reserves.
set(_cpu "${_cpu} -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${_cpu}")
set(CMAKE_CXX_FLAGS_INIT
    "${_cpu} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${_cpu}")
# Our own startup code and linker script; newlib-nano only for what the compiler may call
# (memcpy, memset). No syscall stubs: anything that would need them, malloc included, fails
# to link.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-nostartfiles --specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
