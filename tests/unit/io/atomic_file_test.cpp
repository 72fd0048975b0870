// Atomic replacement (io/atomic_file.hpp): the target holds either its old content or the new,
// never a part, and no temporary file is left behind by a failure that the process survives.
#include "io/atomic_file.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

void write_partial_content(const std::filesystem::path& temporary) {
  std::ofstream stream(temporary, std::ios::binary);
  stream << "new but unfinish";
}

TEST(AtomicFile, WritesTextAndLeavesOnlyTheTarget) {
  TemporaryFolder folder;
  write_text_atomically(folder / "run.log", "line 1\nline 2\n");
  EXPECT_EQ(read_whole_file(folder / "run.log"), "line 1\nline 2\n");
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"run.log"});
}

TEST(AtomicFile, ReplacesThePreviousContent) {
  TemporaryFolder folder;
  write_text_atomically(folder / "metrics.json", "a much longer old content");
  write_text_atomically(folder / "metrics.json", "new");
  EXPECT_EQ(read_whole_file(folder / "metrics.json"), "new");  // no tail of the old content
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"metrics.json"});
}

TEST(AtomicFile, KeepsOldContentAndRethrowsWhenTheWriterThrows) {
  TemporaryFolder folder;
  const auto target = folder / "timeseries.csv";
  write_text_atomically(target, "old");
  try {
    write_file_atomically(target, [](const std::filesystem::path& temporary) {
      write_partial_content(temporary);
      throw std::logic_error("writer failed half-way");
    });
    FAIL() << "the writer's exception was swallowed";
  } catch (const std::logic_error& error) {
    EXPECT_STREQ(error.what(), "writer failed half-way");  // the same exception, unchanged
  }
  EXPECT_EQ(read_whole_file(target), "old");
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"timeseries.csv"});
}

TEST(AtomicFile, TheTemporaryIsInTheTargetsFolderAndHidden) {
  TemporaryFolder folder;
  std::filesystem::path seen;
  write_file_atomically(folder / "a.vtp", [&](const std::filesystem::path& temporary) {
    seen = temporary;
    write_partial_content(temporary);
  });
  EXPECT_EQ(seen.parent_path(), folder.path());  // same file system, so rename is atomic
  EXPECT_EQ(seen.filename().string().rfind(".a.vtp.tmp.", 0), 0u) << seen;
}

TEST(AtomicFile, AWriterThatProducesNoFileIsAnError) {
  TemporaryFolder folder;
  const auto target = folder / "frame.vtp";
  try {
    write_file_atomically(target, [](const std::filesystem::path&) {});
    FAIL() << "no error";
  } catch (const OutputError& error) {
    EXPECT_EQ(error.file(), target);
  }
  EXPECT_TRUE(folder.entries().empty());
}

TEST(AtomicFile, AMissingFolderIsAnErrorNamingTheFile) {
  TemporaryFolder folder;
  const auto target = folder / "no_such_folder" / "metrics.json";
  try {
    write_text_atomically(target, "{}");
    FAIL() << "no error";
  } catch (const OutputError& error) {
    EXPECT_EQ(error.file(), target);
    EXPECT_NE(std::string(error.what()).find("no_such_folder"), std::string::npos) << error.what();
  }
}

// A run killed while it writes: a child process starts replacing the file and dies (_exit, no
// clean-up, as under SIGKILL) half-way through; the target still holds the old content.
TEST(AtomicFile, AProcessKilledWhileWritingLeavesThePreviousVersion) {
  TemporaryFolder folder;
  const auto target = folder / "run.pvd";
  write_text_atomically(target, "previous version");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    write_file_atomically(target, [](const std::filesystem::path& temporary) {
      write_partial_content(temporary);
      ::_exit(0);
    });
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);  // it died inside the writer, as intended
  EXPECT_EQ(read_whole_file(target), "previous version");
  // The dead process could not clean up: its hidden temporary stays beside the target.
  EXPECT_EQ(folder.entries().size(), 2u);
}

}  // namespace
}  // namespace runout::io
