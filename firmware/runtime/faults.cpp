#include "runtime/faults.hpp"

#include "protocol/text_writer.hpp"

namespace stewart::runtime {

bool fault_name(std::uint32_t bit, char* out, unsigned size) noexcept {
  for (const FaultInfo& f : kFaultTable) {
    if (bit < f.first_bit || bit >= f.first_bit + f.bits) continue;
    protocol::TextWriter w(out, size);
    w.text(f.name);
    if (f.bits > 1) w.text("_").decimal(bit - f.first_bit);
    return w.finish() > 0;
  }
  return false;
}

}  // namespace stewart::runtime
