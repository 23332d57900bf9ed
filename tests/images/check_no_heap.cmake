# Fails if firmware code can reach an allocator or printf: malloc and friends, operator
# new/delete, the printf family (and puts),
# or the sbrk hook newlib's allocator needs.
#   cmake -DIMAGE=file.elf -DNM=... -P this     an image: no such symbol may be defined
#   cmake -DLIBRARY=lib.a -DNM=... -P this      a library: no object may reference one
set(_heap "malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r|_Znw[jm]|_Zna[jm]|_Zdl|_Zda|operator new|operator delete|[a-z_]*printf|_printf_r|_vfprintf_r|puts")
if(DEFINED IMAGE)
  set(_file ${IMAGE})
  set(_args --defined-only -C)
  set(_what "defines")
elseif(DEFINED LIBRARY)
  set(_file ${LIBRARY})
  set(_args -u)
  set(_what "references")
else()
  message(FATAL_ERROR "pass -DIMAGE=... or -DLIBRARY=...")
endif()
execute_process(COMMAND ${NM} ${_args} ${_file} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${_file}")
endif()
string(REGEX MATCHALL "[^\n]* (${_heap})[^\n]*\n" hits "${syms}")
if(hits)
  message(FATAL_ERROR "${_file} ${_what} heap symbols:\n${hits}")
endif()
string(REGEX MATCHALL "\n" lines "${syms}")
list(LENGTH lines n)
message(STATUS "${_file}: ${n} symbol lines, no allocator")
