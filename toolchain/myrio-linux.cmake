# NI myRIO-1900: NI Linux Real-Time on a Zynq-7010, ARMv7 with the soft-float ABI (NI's own
# toolchain is "cortexa9-vfpv3"). Debian's arm-linux-gnueabi cross compiler by default; to
# build with NI's toolchain instead (the safe choice for deployment, since the target's
# glibc may be older than Debian's), configure with
#   -DSTEWART_MYRIO_PREFIX=/path/to/bin/arm-nilrt-linux-gnueabi-
#   -DSTEWART_MYRIO_SYSROOT=/path/to/sysroots/cortexa9-vfpv3-nilrt-linux-gnueabi
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(STEWART_TARGET "myrio" CACHE STRING "" FORCE)

set(STEWART_MYRIO_PREFIX "arm-linux-gnueabi-" CACHE STRING
    "cross compiler prefix (Debian's by default, or NI's arm-nilrt-linux-gnueabi-)")
set(STEWART_MYRIO_SYSROOT "" CACHE PATH "sysroot of NI's toolchain (empty for Debian's)")

set(CMAKE_C_COMPILER ${STEWART_MYRIO_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${STEWART_MYRIO_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${STEWART_MYRIO_PREFIX}gcc)

set(_cpu "-march=armv7-a -mtune=cortex-a9 -mfpu=vfpv3 -mfloat-abi=softfp")
set(CMAKE_C_FLAGS_INIT "${_cpu}")
set(CMAKE_CXX_FLAGS_INIT "${_cpu}")
set(CMAKE_ASM_FLAGS_INIT "${_cpu}")
# Dynamic glibc (a static glibc program cannot reliably dlopen the NI FPGA library), with
# libstdc++ and libgcc linked in so the target needs no matching C++ runtime.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static-libstdc++ -static-libgcc")

if(STEWART_MYRIO_SYSROOT)
  set(CMAKE_SYSROOT ${STEWART_MYRIO_SYSROOT})
  set(_runtime ${STEWART_MYRIO_SYSROOT})
else()
  set(_runtime /usr/arm-linux-gnueabi)  # Debian's libc6-armel-cross
endif()
set(CMAKE_FIND_ROOT_PATH ${_runtime})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -L ${_runtime})
set(STEWART_MYRIO_RUNTIME ${_runtime} CACHE INTERNAL "the runtime qemu-arm -L runs the binary on")
