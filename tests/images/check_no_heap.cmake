# Fails if a firmware image links an allocator: malloc and friends, operator new/delete,
# or the sbrk hook newlib's allocator would need.  cmake -DIMAGE=... -DNM=... -P this
execute_process(COMMAND ${NM} --defined-only -C ${IMAGE} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${IMAGE}")
endif()
string(REGEX MATCHALL "[^\n]* (malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r|operator new[^\n]*|operator delete[^\n]*)\n" hits "${syms}")
if(hits)
  message(FATAL_ERROR "heap symbols in ${IMAGE}:\n${hits}")
endif()
string(REGEX MATCHALL "\n" lines "${syms}")
list(LENGTH lines n)
message(STATUS "${IMAGE}: ${n} symbols, no allocator")
