// The atomic-write facility (io/atomic_file.hpp): a failed write leaves no file and names the OS
// error; a complete write replaces the old file whole. "Disk full" is produced with
// RLIMIT_FSIZE in a forked child (writes past the limit fail with EFBIG; SIGXFSZ ignored).
#include "awefarm/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/plot/figure.hpp"
#include "temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::InputError;
using awefarm::io::WriteError;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_atomic_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int entries() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) {
      (void)e;
      ++n;
    }
    return n;
  }
  fs::path dir_;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `body` in a child whose files may not exceed `limit` bytes; returns the child's exit
/// code (body's return value; 99 if it threw something unexpected).
int with_file_size_limit(rlim_t limit, const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{limit, limit};
    setrlimit(RLIMIT_FSIZE, &rl);
    int rc = 99;
    try {
      rc = body();
    } catch (...) {
    }
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST_F(AtomicFile, WritesAndReplacesWholeFiles) {
  const auto p = dir_ / "a.txt";
  awefarm::io::write_file_atomic(p, "first version\n");
  EXPECT_EQ(slurp(p), "first version\n");
  awefarm::io::write_file_atomic(p, "second\n");
  EXPECT_EQ(slurp(p), "second\n");
  EXPECT_EQ(entries(), 1);  // no temporary left behind
}

TEST_F(AtomicFile, WriteBeyondTheFileSizeLimitFailsWithTheOsErrorAndLeavesNothing) {
  const auto p = dir_ / "big.json";
  const int rc = with_file_size_limit(4096, [&] {
    try {
      awefarm::io::write_file_atomic(p, std::string(100000, 'x'));
    } catch (const WriteError& e) {
      const std::string what = e.what();
      if (e.code().value() != EFBIG) return 2;
      if (what.find("big.json") == std::string::npos) return 3;
      if (what.find(std::error_code(EFBIG, std::generic_category()).message()) == std::string::npos)
        return 4;
      return 0;
    }
    return 1;  // no error: the truncated write was called a success
  });
  EXPECT_EQ(rc, 0);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(entries(), 0);  // the temporary was removed too
}

TEST_F(AtomicFile, FailedWriteKeepsTheOldFile) {
  const auto p = dir_ / "keep.txt";
  awefarm::io::write_file_atomic(p, "old");
  const int rc = with_file_size_limit(1024, [&] {
    try {
      awefarm::io::write_file_atomic(p, std::string(5000, 'n'));
    } catch (const WriteError&) {
      return 0;
    }
    return 1;
  });
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(slurp(p), "old");
  EXPECT_EQ(entries(), 1);
}

TEST_F(AtomicFile, MissingFolderIsAWriteErrorWithErrno) {
  try {
    awefarm::io::write_file_atomic(dir_ / "no" / "such" / "f.txt", "x");
    ADD_FAILURE() << "no error";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.code().value(), ENOENT) << e.what();
  }
}

TEST_F(AtomicFile, WriteTextOfOutputDirIsAtomicToo) {
  const int rc = with_file_size_limit(2048, [&] {
    awefarm::io::OutputDir out(dir_ / "res");
    try {
      awefarm::io::write_text(out.stage("solution.json"), std::string(50000, '{'));
    } catch (const WriteError& e) {
      return e.code().value() == EFBIG ? 0 : 2;
    }
    return 1;
  });
  EXPECT_EQ(rc, 0);
  EXPECT_FALSE(fs::exists(dir_ / "res" / "solution.json"));
}

TEST_F(AtomicFile, TruncatedFigureIsNotCalledComplete) {
  // PLplot writes through its own FILE* and does not report the failed writes: Figure::save must
  // notice the incomplete file itself.
  awefarm::plot::Figure fig(awefarm::plot::kColumnWidthIn, 2.6);
  auto& p = fig.panel(0, 0);
  p.set_limits(0, 1, 0, 1);
  std::vector<double> x, y;
  for (int i = 0; i <= 2000; ++i) {
    x.push_back(i / 2000.0);
    y.push_back(0.5 + 0.4 * std::sin(40.0 * i / 2000.0));
  }
  p.line(x, y);
  p.set_labels("x", "y", "a figure larger than the file-size limit");
  const auto fine = fig.save(dir_ / "full");
  ASSERT_EQ(fine.size(), 3u);
  std::uintmax_t smallest = UINTMAX_MAX;
  for (const auto& f : fine) smallest = std::min(smallest, fs::file_size(f));
  ASSERT_GT(smallest, 2048u);
  for (auto format : {awefarm::plot::ImageFormat::kSvg, awefarm::plot::ImageFormat::kPng,
                      awefarm::plot::ImageFormat::kPdf}) {
    const auto stem = dir_ / ("cut_" + awefarm::plot::extension(format));
    const int rc = with_file_size_limit(smallest / 2, [&] {
      try {
        (void)fig.save(stem, {format});
      } catch (const WriteError&) {
        return 0;
      }
      return 1;  // a truncated figure reported as written
    });
    EXPECT_EQ(rc, 0) << awefarm::plot::extension(format);
    auto path = stem;
    path += "." + awefarm::plot::extension(format);
    EXPECT_FALSE(fs::exists(path)) << path;
  }
  EXPECT_EQ(entries(), 3);  // only the three complete figures; no temporaries
}

TEST_F(AtomicFile, OutputDirNamesTheArgumentThatGaveTheFolder) {
  // `report DIR` has no --out: its folder errors must not name one (/proc refuses new folders,
  // even for root).
  try {
    awefarm::io::OutputDir out("/proc/awefarm-no-such-folder", "report DIR");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "report DIR");
    EXPECT_EQ(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  EXPECT_THROW(awefarm::io::OutputDir(""), InputError);  // `--out ''`
}

TEST_F(AtomicFile, ReadInputFileRefusesFoldersDevicesAndHugeFiles) {
  const auto expect_refused = [](const fs::path& p, std::uintmax_t max, const char* rule) {
    try {
      (void)awefarm::io::read_input_file(p, "scenario", max);
      ADD_FAILURE() << p << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
      EXPECT_EQ(e.field(), "scenario");
    }
  };
  expect_refused(dir_, awefarm::io::kMaxInputFileBytes, "is a folder");
  expect_refused("/dev/zero", awefarm::io::kMaxInputFileBytes, "not a regular file");
  expect_refused(dir_ / "missing.toml", awefarm::io::kMaxInputFileBytes, "No such file");
  const auto big = dir_ / "big.toml";
  std::ofstream(big) << std::string(2000, '#');
  expect_refused(big, 1000, "limited to 1000 bytes");
  EXPECT_EQ(awefarm::io::read_input_file(big, "scenario", 2000).size(), 2000u);
}

}  // namespace
