#include "host_shell.hpp"

namespace stewart::bsp {

runtime::TickOutputs HostShell::run_tick(bool run_background) {
  runtime::TickInputs in{};
  dev_.sample_adc(in.adc_code);
  std::uint64_t before = count();
  const runtime::TickOutputs out = fw_.on_tick(in);
  fw_allocs_ += count() - before;
  dev_.apply(out);
  if (!run_background) return out;

  std::uint8_t buf[512];
  for (std::size_t n; (n = dev_.read_imu(buf, sizeof buf)) > 0;) {
    before = count();
    fw_.on_imu_bytes(buf, n);
    fw_allocs_ += count() - before;
  }
  for (std::size_t n; (n = dev_.read_link(buf, sizeof buf)) > 0;) {
    before = count();
    fw_.on_link_bytes(buf, n);
    fw_allocs_ += count() - before;
  }
  before = count();
  fw_.run_pending();
  fw_allocs_ += count() - before;
  if (std::size_t n = 0; const std::uint8_t* image = fw_.save_request(n)) fw_.save_done(dev_.store_params(image, n));
  for (;;) {
    before = count();
    const std::size_t n = fw_.take_link_bytes(buf, sizeof buf);
    fw_allocs_ += count() - before;
    if (n == 0) break;
    dev_.write_link(buf, n);
  }
  return out;
}

}  // namespace stewart::bsp
