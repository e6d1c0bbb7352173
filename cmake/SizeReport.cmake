# Writes the size report of the device build and fails if the firmware exceeds its budgets
# (system.md: flash <= 256 KiB = text + data, static RAM <= 512 KiB = data + bss).
# External RAM (sections at or above 0x60000000: frame buffers) is listed but not counted in
# the on-chip static RAM.
# usage: cmake -DSIZE=<arm-none-eabi-size> -DLIB=<libslv_shared.a> -DELF=<image.elf> -DOUT=<report>
#              [-DFLASH_BUDGET=bytes] [-DRAM_BUDGET=bytes] [-DEXTERNAL_BUDGET=bytes] -P SizeReport.cmake
foreach(var SIZE LIB ELF OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "SizeReport: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED FLASH_BUDGET)
  set(FLASH_BUDGET 262144)
endif()
if(NOT DEFINED RAM_BUDGET)
  set(RAM_BUDGET 524288)
endif()

function(run_size out_var)
  execute_process(COMMAND ${SIZE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "SizeReport: ${SIZE} ${ARGN} failed: ${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

run_size(lib_sizes -t ${LIB})        # Berkeley format, one line per object, then (TOTALS)
run_size(elf_sizes ${ELF})
run_size(elf_sections -A -d ${ELF})  # SysV format: section, size, address

if(NOT elf_sizes MATCHES "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)")
  message(FATAL_ERROR "SizeReport: cannot parse the size of ${ELF}:\n${elf_sizes}")
endif()
set(text ${CMAKE_MATCH_1})
set(data ${CMAKE_MATCH_2})
set(bss ${CMAKE_MATCH_3})

# 0x60000000 = 1610612736
set(external 0)
set(external_list "")
string(REPLACE "\n" ";" lines "${elf_sections}")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ ]+)[ \t]+([0-9]+)[ \t]+([0-9]+)$" AND CMAKE_MATCH_3 GREATER_EQUAL 1610612736)
    math(EXPR external "${external} + ${CMAKE_MATCH_2}")
    string(APPEND external_list "  ${CMAKE_MATCH_1}: ${CMAKE_MATCH_2} bytes\n")
  endif()
endforeach()

math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss} - ${external}")
set(verdict OK)
if(flash GREATER FLASH_BUDGET OR ram GREATER RAM_BUDGET)
  set(verdict "OVER BUDGET")
endif()
# -DEXTERNAL_BUDGET=bytes: the external RAM the image may use (0 for line streaming: no frame buffer).
if(DEFINED EXTERNAL_BUDGET AND external GREATER EXTERNAL_BUDGET)
  set(verdict "OVER BUDGET (external RAM ${external} > ${EXTERNAL_BUDGET})")
endif()

set(external_note "")
if(DEFINED EXTERNAL_BUDGET)
  set(external_note " (budget ${EXTERNAL_BUDGET})")
endif()
file(WRITE ${OUT} "Size report of the Cortex-M7 build (arm-none-eabi-size, bytes)\n\n"
  "== ${LIB} (per object, then totals)\n${lib_sizes}\n"
  "== ${ELF}\n${elf_sizes}\n"
  "External RAM (0x60000000, not on-chip; in bss above):\n${external_list}\n"
  "flash      = text + data                  = ${flash} (budget ${FLASH_BUDGET})\n"
  "static RAM = data + bss - external RAM    = ${ram} (budget ${RAM_BUDGET}; includes the stack)\n"
  "external RAM                              = ${external}${external_note}\n"
  "verdict: ${verdict}\n")

message(STATUS "size report: flash ${flash}/${FLASH_BUDGET}, static RAM ${ram}/${RAM_BUDGET} bytes: ${verdict} (${OUT})")
if(NOT verdict STREQUAL "OK")
  message(FATAL_ERROR "SizeReport: ${ELF} is over its budget, see ${OUT}")
endif()
