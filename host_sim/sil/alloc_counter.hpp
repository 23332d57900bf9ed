// Heap allocations made on this thread since it started, counted by the simulator's
// replacement of the global operator new (alloc_counter.cpp). The SIL shell reads it around
// every firmware call; ODE and the simulator allocate freely.
#pragma once

#include <cstdint>

namespace stewart::sim {

std::uint64_t allocation_count();

}  // namespace stewart::sim
