# Fails if a linked firmware ELF contains the heap, operator new/delete or the C++ exception
# machinery (system.md: no heap at all, no exceptions). Lists every offending symbol.
# usage: cmake -DNM=<arm-none-eabi-nm> -DELF=<file.elf> -P CheckNoHeapNoThrow.cmake
foreach(var NM ELF)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "CheckNoHeapNoThrow: -D${var}=... is required")
  endif()
endforeach()

execute_process(COMMAND ${NM} --format=posix ${ELF}
                RESULT_VARIABLE rc OUTPUT_VARIABLE symbols ERROR_VARIABLE errors)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CheckNoHeapNoThrow: ${NM} failed on ${ELF}: ${errors}")
endif()

# Allocation (C and newlib reentrant variants), operator new/new[]/delete/delete[] in all
# mangled forms, and the throw/catch runtime.
set(forbidden_regex
  "^(malloc|free|calloc|realloc|memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|_memalign_r|_sbrk|_sbrk_r)$"
  "^_Zn[wa]" "^_Zd[la]"
  "^(__cxa_throw|__cxa_rethrow|__cxa_allocate_exception|__cxa_begin_catch|__cxa_end_catch|__gxx_personality_v0)$")

string(REPLACE "\n" ";" lines "${symbols}")
set(offending "")
foreach(line IN LISTS lines)
  string(REGEX MATCH "^[^ ]+" name "${line}")
  foreach(regex IN LISTS forbidden_regex)
    if(name MATCHES "${regex}")
      list(APPEND offending "${line}")
      break()
    endif()
  endforeach()
endforeach()

if(offending)
  list(LENGTH offending count)
  list(JOIN offending "\n  " listing)
  message(FATAL_ERROR "CheckNoHeapNoThrow FAILED: ${ELF} contains ${count} forbidden symbol(s) "
                      "(name type value size):\n  ${listing}")
endif()
message(STATUS "CheckNoHeapNoThrow: ${ELF}: no heap, new/delete or exception symbols")
