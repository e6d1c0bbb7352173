# Cross build for the in-housing Cortex-M7 with Debian's arm-none-eabi-gcc (newlib).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(CMAKE_C_COMPILER arm-none-eabi-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER arm-none-eabi-g++ REQUIRED)
set(CMAKE_ASM_COMPILER ${CMAKE_C_COMPILER})

# Bare metal has no crt/syscalls for a test link: let compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-M7 with the double-precision FPU (hard-float ABI, the thumb/v7e-m+dp/hard multilib).
# Separate sections per function/object so that --gc-sections can drop what a program never uses.
# (CMake passes the compile flags to the link step too, so the multilib is chosen there as well.)
set(SLV_M7_ARCH_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${SLV_M7_ARCH_FLAGS} -ffunction-sections -fdata-sections")
# -Wno-psabi: silences GCC's notes that the ABI of some std:: iterators changed in GCC 7.1.
set(CMAKE_CXX_FLAGS_INIT "${SLV_M7_ARCH_FLAGS} -ffunction-sections -fdata-sections -Wno-psabi")
set(CMAKE_ASM_FLAGS_INIT "${SLV_M7_ARCH_FLAGS}")

# Binary utilities used by the size report and the build checks.
find_program(SLV_ARM_OBJCOPY arm-none-eabi-objcopy REQUIRED)
find_program(SLV_ARM_SIZE arm-none-eabi-size REQUIRED)
find_program(SLV_ARM_NM arm-none-eabi-nm REQUIRED)
find_program(SLV_ARM_OBJDUMP arm-none-eabi-objdump REQUIRED)

# Headers and libraries come from the toolchain's newlib only, programs from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(CMAKE_EXECUTABLE_SUFFIX_C .elf)
set(CMAKE_EXECUTABLE_SUFFIX_CXX .elf)
