# Guards the bulk LBM kernel's vectorisation factor, without timing (run by ctest; see
# CMakeLists.txt, test lbm_vectorisation_factor).
#
# Compiles SRC (sim/lbm/collision.cpp) with the flags of its real build (read from
# compile_commands.json) plus GCC's vectoriser report, finds the loop on the line after the
# "// VF-CHECK:" marker and checks, for each of the 12 kernel variants (BGK/TRT/MRT x
# forced/unforced x float/double), that the factor the vectoriser chose equals the natural
# width of one vector register: 64 / sizeof(T) with AVX-512 (zmm), 32 / sizeof(T) with AVX/AVX2 or
# -mprefer-vector-width=256, 16 / sizeof(T) with SSE2/NEON. A 1-byte type in the loop (a solid
# flag) makes the factor 64 whatever T is, and the test fails.
# Inputs: -DCXX=compiler -DCXX_ID=GNU|Clang|... -DBUILD_DIR=... -DSRC=path [-DFILE_KEY=path in
# compile_commands.json, default SRC]. Prints "SKIP: ..." (ctest: skipped) where the compiler
# has no report.
cmake_minimum_required(VERSION 3.22)
if(NOT CXX_ID STREQUAL "GNU")
  message("SKIP: the vectorisation-factor check reads GCC's -fopt-info report; compiler is ${CXX_ID}")
  return()
endif()
if(NOT FILE_KEY)
  set(FILE_KEY ${SRC})
endif()

# ---- the compile command of the real build ----
file(READ ${BUILD_DIR}/compile_commands.json _db)
string(JSON _n LENGTH "${_db}")
math(EXPR _last "${_n} - 1")
set(_cmd "")
foreach(i RANGE ${_last})
  string(JSON _f GET "${_db}" ${i} file)
  if(_f STREQUAL FILE_KEY)
    string(JSON _cmd GET "${_db}" ${i} command)
    string(JSON _dir GET "${_db}" ${i} directory)
  endif()
endforeach()
if(_cmd STREQUAL "")
  message(FATAL_ERROR "no compile command for ${FILE_KEY} in ${BUILD_DIR}/compile_commands.json")
endif()
separate_arguments(_args UNIX_COMMAND "${_cmd}")
list(POP_FRONT _args _compiler)
# Drop the output and the source, keep every flag.
set(_flags "")
set(_skip FALSE)
foreach(a IN LISTS _args)
  if(_skip)
    set(_skip FALSE)
  elseif(a STREQUAL "-o")
    set(_skip TRUE)
  elseif(a STREQUAL "-c" OR a STREQUAL FILE_KEY)
  else()
    list(APPEND _flags "${a}")
  endif()
endforeach()

# ---- the natural vector width from the same flags ----
execute_process(COMMAND ${_compiler} ${_flags} -dM -E -x c++ /dev/null
                OUTPUT_VARIABLE _macros WORKING_DIRECTORY ${_dir} RESULT_VARIABLE _rc)
execute_process(COMMAND ${_compiler} ${_flags} -Q --help=target
                OUTPUT_VARIABLE _target ERROR_QUIET WORKING_DIRECTORY ${_dir})
set(_prefer "none")
if(_target MATCHES "-mprefer-vector-width=[ \t]+([a-z0-9]+)")
  set(_prefer ${CMAKE_MATCH_1})
endif()
if(_macros MATCHES "#define __AVX512F__ 1" AND NOT _prefer MATCHES "^(128|256)$")
  set(_bytes 64)
elseif(_macros MATCHES "#define __AVX__ 1" AND NOT _prefer STREQUAL "128")
  set(_bytes 32)
elseif(_macros MATCHES "#define (__SSE2__|__ARM_NEON) 1")
  set(_bytes 16)
else()
  message("SKIP: no known SIMD instruction set in the flags (${_flags})")
  return()
endif()
math(EXPR _lanes_double "${_bytes} / 8")
math(EXPR _lanes_float "${_bytes} / 4")
message("flags: ${_flags}")
message("natural width: ${_bytes} B (prefer-vector-width ${_prefer}): "
        "VF ${_lanes_double} for double, ${_lanes_float} for float")

# ---- the marked loop ----
file(STRINGS ${SRC} _lines)
set(_ln 0)
set(_marker 0)
set(_loop 0)
foreach(l IN LISTS _lines)
  math(EXPR _ln "${_ln} + 1")
  if(_marker EQUAL 0 AND l MATCHES "// VF-CHECK:")
    set(_marker ${_ln})
  elseif(_marker GREATER 0 AND _loop EQUAL 0 AND l MATCHES "^[ \t]*for[ \t]*\\(")
    set(_loop ${_ln})
  endif()
endforeach()
if(_loop EQUAL 0)
  message(FATAL_ERROR "no loop after a // VF-CHECK: marker in ${SRC}")
endif()
get_filename_component(_base ${SRC} NAME)

# ---- the vectoriser's report ----
set(_report ${CMAKE_CURRENT_BINARY_DIR}/vf_report_${_base}.txt)
file(REMOVE ${_report})  # GCC appends to an existing report
# -fno-ipa-icf: BGK and TRT unforced compile to the same body and would be folded into one
# function; unfolded, each variant gets its own report (the factor chosen does not change).
execute_process(COMMAND ${_compiler} ${_flags} -fno-ipa-icf -fopt-info-vec-all-internals=${_report}
                        -c ${SRC} -o ${CMAKE_CURRENT_BINARY_DIR}/vf_check_${_base}.o
                WORKING_DIRECTORY ${_dir} RESULT_VARIABLE _rc ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "compiling ${SRC} failed: ${_err}")
endif()
# GCC places an `omp simd` loop at its `for` line or the line after it.
math(EXPR _next "${_loop} + 1")
file(STRINGS ${_report} _rep REGEX "${_base}:(${_loop}|${_next}):[0-9]+: ")
if(NOT _rep)
  message("SKIP: the compiler wrote no vectoriser report for ${_base}:${_loop}")
  return()
endif()
# Per analysed loop instance: the last "vectorization factor = N" before "Choosing vector mode M"
# is the factor of the chosen main loop (epilogue choices are reported as "epilogue vector mode").
set(_vf "")
set(_ok_d 0)
set(_ok_f 0)
set(_bad "")
foreach(r IN LISTS _rep)
  if(r MATCHES "vectorization factor = ([0-9]+)")
    set(_vf ${CMAKE_MATCH_1})
  elseif(r MATCHES "Choosing vector mode (V([0-9]+)([A-Z]+))")
    set(_mode ${CMAKE_MATCH_1})
    set(_kind ${CMAKE_MATCH_3})
    if(_kind STREQUAL "DF")
      set(_want ${_lanes_double})
    elseif(_kind STREQUAL "SF")
      set(_want ${_lanes_float})
    else()
      list(APPEND _bad "mode ${_mode} (not a float/double mode), VF ${_vf}")
      continue()
    endif()
    if(_vf STREQUAL _want)
      if(_kind STREQUAL "DF")
        math(EXPR _ok_d "${_ok_d} + 1")
      else()
        math(EXPR _ok_f "${_ok_f} + 1")
      endif()
    else()
      list(APPEND _bad "mode ${_mode}: VF ${_vf}, expected ${_want}")
    endif()
  endif()
endforeach()
message("${_base}:${_loop}: ${_ok_d} double and ${_ok_f} float variants at the natural VF")
if(_bad)
  string(REPLACE ";" "\n  " _bad "${_bad}")
  message(FATAL_ERROR "bulk loop ${_base}:${_loop} not at the natural width:\n  ${_bad}")
endif()
# 6 variants per precision (the loop's function is kept out of line: one copy per variant).
if(NOT _ok_d EQUAL 6 OR NOT _ok_f EQUAL 6)
  message(FATAL_ERROR "expected 6 double and 6 float variants vectorised at ${_base}:${_loop}, "
                      "found ${_ok_d} and ${_ok_f} (report: ${_report})")
endif()
