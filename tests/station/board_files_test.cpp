// The myRIO shell's files, on the host: the parameter file written atomically (the old
// image survives a write cut short at any step, a stale temporary file is harmless), read
// back whole, refused when others may read it; and the key file's format and permissions.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "key_file.hpp"
#include "param_file.hpp"

namespace stewart::bsp {
namespace {

using myrio::ParamFileRead;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    char t[] = "/tmp/stewart_files_XXXXXX";
    ASSERT_NE(mkdtemp(t), nullptr);
    dir = t;
  }
  void TearDown() override {
    for (const char* f : {"/params.bin", "/params.bin.tmp", "/key"}) std::remove((dir + f).c_str());
    rmdir(dir.c_str());
  }
  std::vector<std::uint8_t> read(const std::string& path, ParamFileRead want = ParamFileRead::ok) {
    std::vector<std::uint8_t> buf(1024);
    std::size_t n = 0;
    const char* error = "";
    EXPECT_EQ(myrio::read_param_file(path.c_str(), buf.data(), buf.size(), n, error), want) << error;
    buf.resize(n);
    return buf;
  }
  void write_raw(const std::string& path, const std::string& text, mode_t mode) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
    ASSERT_EQ(chmod(path.c_str(), mode), 0);
  }
  std::string dir;
};

using ParamFile = TempDir;
using KeyFile = TempDir;

TEST_F(ParamFile, WritesAtomicallyAndReadsBack) {
  const std::string path = dir + "/params.bin";
  read(path, ParamFileRead::missing);
  const std::vector<std::uint8_t> a = {1, 2, 3, 4, 5};
  const char* error = "";
  ASSERT_TRUE(myrio::write_param_file(path.c_str(), a.data(), a.size(), error)) << error;
  EXPECT_EQ(read(path), a);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U);
  EXPECT_NE(access((path + ".tmp").c_str(), F_OK), 0) << "no temporary file left behind";
  // A power cut after the temporary file was (partly) written but before the rename: the
  // old image is still the file, and the next save goes through regardless.
  write_raw(path + ".tmp", "half", 0644);
  EXPECT_EQ(read(path), a);
  const std::vector<std::uint8_t> b(300, 7);
  ASSERT_TRUE(myrio::write_param_file(path.c_str(), b.data(), b.size(), error)) << error;
  EXPECT_EQ(read(path), b);
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600U) << "a stale temporary file's mode is not inherited";
}

TEST_F(ParamFile, RefusesWhatItCannotTrust) {
  const std::string path = dir + "/params.bin";
  write_raw(path, "0123456789", 0644);
  read(path, ParamFileRead::error);  // others may read the key in it
  ASSERT_EQ(chmod(path.c_str(), 0600), 0);
  EXPECT_EQ(read(path).size(), 10U);
  std::vector<std::uint8_t> small(4);
  std::size_t n = 0;
  const char* error = "";
  EXPECT_EQ(myrio::read_param_file(path.c_str(), small.data(), small.size(), n, error), ParamFileRead::error);
  EXPECT_EQ(myrio::read_param_file(dir.c_str(), small.data(), small.size(), n, error), ParamFileRead::error)
      << "a folder is not a parameter file";
  // The file's own folder is made on first use, root's alone; a missing parent is an error
  // that says so and leaves nothing.
  const std::string fresh = dir + "/etc_stewart/params.bin";
  const std::uint8_t x = 1;
  ASSERT_TRUE(myrio::write_param_file(fresh.c_str(), &x, 1, error)) << error;
  struct stat st {};
  ASSERT_EQ(stat((dir + "/etc_stewart").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700U);
  std::remove(fresh.c_str());
  rmdir((dir + "/etc_stewart").c_str());
  const std::string nowhere = dir + "/no/such/params.bin";
  EXPECT_FALSE(myrio::write_param_file(nowhere.c_str(), &x, 1, error));
  EXPECT_NE(std::string(error).find("folder"), std::string::npos) << error;
}

TEST_F(KeyFile, ReadsSixtyFourHexDigitsFromAPrivateFile) {
  const std::string path = dir + "/key";
  write_raw(path, std::string(62, '0') + "aF\n", 0600);
  std::uint8_t key[protocol::kKeySize];
  const char* error = "";
  ASSERT_TRUE(read_key_file(path.c_str(), key, error)) << error;
  EXPECT_EQ(key[31], 0xAF);
  EXPECT_EQ(key[0], 0x00);
  for (const std::string& bad : {std::string(63, '1'), std::string(65, '1'), std::string(63, '1') + "g",
                                 std::string(64, '1') + "\n\n", std::string()}) {
    write_raw(path, bad, 0600);
    EXPECT_FALSE(read_key_file(path.c_str(), key, error)) << bad;
  }
  write_raw(path, std::string(64, '1'), 0640);
  EXPECT_FALSE(read_key_file(path.c_str(), key, error));
  EXPECT_NE(std::string(error).find("open to others"), std::string::npos);
  EXPECT_FALSE(read_key_file((dir + "/none").c_str(), key, error));
}

}  // namespace
}  // namespace stewart::bsp
