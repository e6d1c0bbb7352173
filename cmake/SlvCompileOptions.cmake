# Compile options shared by every target of the project.

# Warnings for all project code.
add_library(slv_warnings INTERFACE)
target_compile_options(slv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion)

# The rules for code that runs in the housing (shared/ and firmware/): no exceptions, no RTTI.
# Applied on the host build too, so that shared/ is the same code on both.
add_library(slv_embedded_rules INTERFACE)
target_compile_options(slv_embedded_rules INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)
