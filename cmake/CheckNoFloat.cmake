# Fails if target code contains floating point: any FPU (VFP) instruction in its disassembly, or
# a call into the soft-float/conversion helpers of libgcc. The shared core is fixed point, so that
# it gives bit-identical results on the device and on x86 (system.md).
# usage: cmake -DOBJDUMP=<arm-none-eabi-objdump> -DNM=<arm-none-eabi-nm> -DFILE=<.a|.o|.elf> -P CheckNoFloat.cmake
foreach(var OBJDUMP NM FILE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "CheckNoFloat: -D${var}=... is required")
  endif()
endforeach()

execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${FILE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE listing ERROR_VARIABLE errors)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CheckNoFloat: ${OBJDUMP} failed on ${FILE}: ${errors}")
endif()

# ARMv7E-M has no NEON/MVE: every mnemonic starting with "v" is an FPU instruction (vadd, vmul,
# vcvt, vmov, vldr, vstr, vpush, vmrs, ...).
set(fpu_insn_regex "^ *[0-9a-f]+:\t(v[a-z0-9]+)(\\.[a-z0-9.]+)?(\t|$)")
string(REPLACE "\n" ";" lines "${listing}")
set(where "?")
set(offending "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ ]+):[ \t]+file format")
    set(object "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^[0-9a-f]+ <(.+)>:$")
    set(where "${object}: ${CMAKE_MATCH_1}")
  elseif(line MATCHES "${fpu_insn_regex}")
    string(STRIP "${line}" insn)
    list(APPEND offending "${where}: ${insn}")
  endif()
endforeach()

# Soft-float arithmetic, int<->float conversions and libm are calls, not FPU instructions.
# (The integer helpers such as __aeabi_ldivmod or __aeabi_llsl are fine.)
set(float_call_regex
  "^(__aeabi_(d[a-z0-9]+|f[a-z0-9]+|c[df][a-z]+|u?[il]2[df]|h2f))( |$)"
  "^(__(add|sub|mul|div|neg|fix|fixuns|float|floatun|extend|trunc|eq|ne|lt|le|gt|ge|unord)[a-z]*[sdtx]f[0-9]?)( |$)"
  "^((sqrt|cbrt|exp|exp2|log|log2|log10|pow|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|floor|ceil|round|lround|llround|rint|lrint|trunc|fabs|fmod|hypot|ldexp|frexp|modf)[fl]?)( |$)")
execute_process(COMMAND ${NM} --format=posix --undefined-only ${FILE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE undefined ERROR_VARIABLE errors)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "CheckNoFloat: ${NM} failed on ${FILE}: ${errors}")
endif()
string(REPLACE "\n" ";" lines "${undefined}")
foreach(line IN LISTS lines)
  foreach(regex IN LISTS float_call_regex)
    if(line MATCHES "${regex}")
      list(APPEND offending "calls ${CMAKE_MATCH_1}")
      break()
    endif()
  endforeach()
endforeach()

if(offending)
  list(REMOVE_DUPLICATES offending)
  list(LENGTH offending count)
  list(JOIN offending "\n  " report)
  message(FATAL_ERROR "CheckNoFloat FAILED: ${FILE} has ${count} floating-point instruction(s)/call(s):\n  ${report}")
endif()
message(STATUS "CheckNoFloat: ${FILE}: no floating-point instructions or helper calls")
