#include "engine/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace heed {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesAndReplaces) {
  const std::string path = testing::FreshTempDir("atomic_replace") + "/out.json";
  ASSERT_TRUE(WriteFileAtomically(path, "first").ok());
  ASSERT_TRUE(WriteFileAtomically(path, "second").ok());
  EXPECT_EQ(ReadAll(path), "second");
}

// Issue 13: the temporary name was path + pid, so two threads writing the
// same path shared it: one truncated or renamed the other's file, and
// calls failed ("cannot replace") or left a mixed file.
TEST(AtomicFile, TwoThreadsWritingOnePathNeverCollide) {
  const std::string dir = testing::FreshTempDir("atomic_threads");
  const std::string path = dir + "/shared.json";
  const std::string a(256 * 1024, 'a');
  const std::string b(256 * 1024, 'b');
  std::atomic<int> failures{0};
  std::string first_failure;
  auto writer = [&](const std::string& contents) {
    for (int i = 0; i < 40; ++i) {
      const Status s = WriteFileAtomically(path, contents);
      if (!s.ok() && failures.fetch_add(1) == 0) first_failure = s.message();
    }
  };
  std::thread ta(writer, a), tb(writer, b);
  ta.join();
  tb.join();
  EXPECT_EQ(failures.load(), 0) << first_failure;
  const std::string final_contents = ReadAll(path);
  EXPECT_TRUE(final_contents == a || final_contents == b)
      << "a mixed file of " << final_contents.size() << " bytes";
  // No temporary file left behind.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, TemporaryNameIsUniquePerCall) {
  EXPECT_NE(AtomicTempName("/tmp/x.json"), AtomicTempName("/tmp/x.json"));
  EXPECT_EQ(ParentFolder("/tmp/a/b.json"), "/tmp/a");
  EXPECT_EQ(ParentFolder("b.json"), ".");
}

TEST(AtomicFile, AFolderThatDoesNotExistIsNamed) {
  const Status s = WriteFileAtomically("/nonexistent-heed-folder/out.json", "x");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent-heed-folder/out.json"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace heed
