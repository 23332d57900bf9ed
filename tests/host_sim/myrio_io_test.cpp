// The myRIO shell's FPGA I/O on the host, against the stand-in for libNiFpga.so
// (tests/myrio/fake_nifpga.c, built for the host here): the compare value at every duty
// edge, an AI code past the converter's top, a library without a needed symbol, and the
// open sequence. The ARM binary is run on the same stand-in under qemu-arm by
// tests/myrio/fake_nifpga_e2e.py.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "myrio_io.hpp"
#include "params/board_myrio.hpp"

namespace stewart::bsp::myrio {
namespace {

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(MyRioIo, CompareValueStaysWithinZeroToMax) {
  const std::uint16_t max = params::kMyRioBoard.pwm_max;
  EXPECT_EQ(MyRioIo::compare_value(0), 0U);
  EXPECT_EQ(MyRioIo::compare_value(16), 0U);  // below one count of 2000
  EXPECT_EQ(MyRioIo::compare_value(17), 1U);
  EXPECT_EQ(MyRioIo::compare_value(8192), 500U);   // 25 %
  EXPECT_EQ(MyRioIo::compare_value(-8192), 500U);  // the sign is the direction lines'
  EXPECT_EQ(MyRioIo::compare_value(32767), max);   // 1999.9: the top count
  EXPECT_EQ(MyRioIo::compare_value(-32768), max);  // 2000 would rest on the counter never passing MAX
  for (std::int32_t d = -32768; d <= 32767; ++d) ASSERT_LE(MyRioIo::compare_value(d), max) << d;
}

class FakeFpga : public ::testing::Test {
 protected:
  void SetUp() override {
    char t[] = "/tmp/stewart_fpga_XXXXXX";
    ASSERT_NE(mkdtemp(t), nullptr);
    dir_ = t;
    log_ = dir_ + "/calls";
    setenv("FAKE_NIFPGA_LOG", log_.c_str(), 1);
  }
  void TearDown() override {
    for (const char* v : {"FAKE_NIFPGA_LOG", "FAKE_NIFPGA_AI", "FAKE_NIFPGA_OPEN_STATUS"}) unsetenv(v);
    std::remove(log_.c_str());
    rmdir(dir_.c_str());
  }
  std::string dir_, log_;
};

TEST_F(FakeFpga, OpensAsNiDoesClampsCodesAndEndsWithEverythingOff) {
  // The stand-in reads its environment once per process: this is the only test that opens it.
  setenv("FAKE_NIFPGA_AI", "0,1,2048,4095,4096,65535", 1);
  MyRioIo io;
  const char* error = "";
  ASSERT_TRUE(io.start(STEWART_FAKE_NIFPGA, params::kMyRioBoard.bitfile, error)) << error;
  std::uint16_t codes[6];
  io.read_codes(codes);
  const std::uint16_t want[6] = {0, 1, 2048, 4095, 4095, 4095};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(codes[i], want[i]) << i;
  runtime::TickOutputs out{};
  out.drives_enabled = true;
  out.duty_q15[0] = -32768;
  io.apply(out);
  io.stop();
  EXPECT_EQ(io.io_errors(), 0U);
  const std::string log = read_all(log_);
  EXPECT_EQ(log.find("Open bitfile=/var/local/natinst/bitfiles/NiFpga_MyRio1900Fpga30.lvbitx "
                     "signature=4FD386524972B31E3A4E27BD3AEC7690 resource=RIO0 attribute=1 -> 0\nReset -> 0\n"
                     "Run attribute=0 -> 0\nReadBool 0x1801E -> 0 value=0x1\n"),
            0U)
      << log.substr(0, 400);
  EXPECT_NE(log.find("WriteU16 0x180FE 0x7CF -> 0"), std::string::npos) << "full duty: compare 1999 of MAX 1999";
  EXPECT_NE(log.find("WriteU8 0x18196 0x2 -> 0"), std::string::npos) << "negative duty: IN2 of leg 1";
  EXPECT_NE(log.rfind("Close attribute=0 -> 0"), std::string::npos);
  EXPECT_EQ(log.find("Initialize"), std::string::npos);
}

TEST(MyRioIoRefusals, ALibraryWithoutANeededSymbolIsNamed) {
  MyRioIo io;
  const char* error = "";
  // libc has none of NI's symbols: the first one looked up is named.
  EXPECT_FALSE(io.start("libc.so.6", params::kMyRioBoard.bitfile, error));
  EXPECT_NE(std::string(error).find("libc.so.6 has no NiFpgaDll_Open"), std::string::npos) << error;
  EXPECT_FALSE(io.start("/nonexistent/libNiFpga.so", params::kMyRioBoard.bitfile, error));
  EXPECT_NE(std::string(error).find("/nonexistent/libNiFpga.so"), std::string::npos) << error;
  EXPECT_FALSE(io.started());
}

}  // namespace
}  // namespace stewart::bsp::myrio
