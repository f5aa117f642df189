// Interrupted stages lose no finished frame and leave no broken file (issue 16):
// SIGINT and SIGTERM stop cleanly with a resume hint and the shell's exit code;
// SIGKILL at random moments of simulate, surface and render, each followed by a
// rerun, ends with the same files as an uninterrupted run; a write that fails
// (a full disk) is a clear error that leaves the frames before it intact.
#include "tests/integration/interruption_util.h"

#include <grp.h>

namespace vslsph {
namespace {
using namespace vslsph::test;

const std::string kTiny2D = std::string(VSLSPH_SOURCE_DIR) + "/scenes/tests/dam_break_2d_tiny.json";

std::vector<std::string> simulate_2d(const fs::path& out) {
  return {"simulate", kTiny2D, "--threads", "2", "--frames", "1-12", "--keep-checkpoints", "0", "--out", out.string()};
}

// Every frame with a checkpoint has its particle file, and nothing half-written is in sight.
void expect_complete_frames(const fs::path& out) {
  for (int f = 1; f <= 12; ++f) {
    char ckpt[64], vdb[64];
    std::snprintf(ckpt, sizeof ckpt, "checkpoint/state_%04d.bin", f);
    std::snprintf(vdb, sizeof vdb, "particles/particles_%04d.vdb", f);
    if (fs::exists(out / ckpt)) {
      EXPECT_TRUE(fs::exists(out / vdb)) << vdb;
    }
  }
}

void check_stop_signal(int sig) {
  const fs::path root = fresh_dir(sig == SIGINT ? "sigint" : "sigterm");
  const fs::path straight = root / "straight", stopped = root / "stopped";
  ASSERT_EQ(run(simulate_2d(straight), root / "straight.log"), 0);
  Child c = start(simulate_2d(stopped), root / "stopped.log");
  ASSERT_TRUE(wait_for(stopped / "checkpoint" / "state_0003.bin"));
  ::kill(c.pid, sig);
  EXPECT_EQ(c.wait(), 128 + sig) << slurp(c.log);
  const std::string log = slurp(c.log);
  EXPECT_NE(log.find("Run the same command again to resume"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(stopped / "checkpoint" / "state_0012.bin")) << "the run finished before the signal";
  EXPECT_TRUE(temporaries(stopped).empty()) << temporaries(stopped).front();
  expect_complete_frames(stopped);
  ASSERT_EQ(run(simulate_2d(stopped), root / "resumed.log"), 0) << slurp(root / "resumed.log");
  EXPECT_EQ(slurp(straight / "checkpoint" / "state_0012.bin"), slurp(stopped / "checkpoint" / "state_0012.bin"))
      << "the resumed run's final state differs from the uninterrupted run's";
  fs::remove_all(root);
}

TEST(Interruption, SigtermStopsCleanlyAndResumes) { check_stop_signal(SIGTERM); }
TEST(Interruption, SigintStopsCleanlyAndResumes) { check_stop_signal(SIGINT); }

TEST(Interruption, RandomKillsOfEveryStageLeaveTheUninterruptedFiles) { survive_random_kills(3, 1); }

// A full disk, imitated with a file-size limit (RLIMIT_FSIZE; no root needed): frames 1-2 were written; the
// resumed run cannot write frame 3.
TEST(Interruption, FailedWriteIsAClearErrorAndKeepsEarlierFrames) {
  const fs::path root = fresh_dir("full");
  const fs::path out = root / "out";
  std::vector<std::string> args = simulate_2d(out);
  args[5] = "1-2";
  ASSERT_EQ(run(args, root / "first.log"), 0);
  const std::string frame2 = slurp(out / "particles" / "particles_0002.vdb");
  const std::string state2 = slurp(out / "checkpoint" / "state_0002.bin");
  const std::string stats = slurp(out / "stats.csv");
  args[5] = "1-6";
  const int code = run(args, root / "full.log", /*file_size_limit=*/4096);
  const std::string log = slurp(root / "full.log");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("error: "), std::string::npos) << log;
  // A particle frame here is about 20 KB: under a 4 KB limit frame 3's cannot be written, and must not
  // appear truncated (OpenVDB's own file writer used to leave one in place, 1 KB long).
  EXPECT_NE(log.find("particles_0003.vdb: write failed"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "particles" / "particles_0003.vdb"));
  EXPECT_EQ(slurp(out / "particles" / "particles_0002.vdb"), frame2);
  EXPECT_EQ(slurp(out / "checkpoint" / "state_0002.bin"), state2);
  EXPECT_EQ(slurp(out / "stats.csv"), stats);
  EXPECT_FALSE(fs::exists(out / "checkpoint" / "state_0003.bin"));
  EXPECT_TRUE(temporaries(out).empty()) << temporaries(out).front();
  // With the space back, the same command resumes.
  EXPECT_EQ(run(args, root / "resumed.log"), 0) << slurp(root / "resumed.log");
  EXPECT_TRUE(fs::exists(out / "checkpoint" / "state_0006.bin"));
  fs::remove_all(root);
}

// An output folder that cannot be made (a file is in its place) is a clear error.
TEST(Interruption, OutputFolderThatIsAFileIsAClearError) {
  const fs::path root = fresh_dir("notdir");
  std::ofstream(root / "out") << "not a folder";
  std::vector<std::string> args = simulate_2d(root / "out");
  const int code = run(args, root / "log");
  const std::string log = slurp(root / "log");
  EXPECT_NE(code, 0);
  EXPECT_NE(log.find("error: "), std::string::npos) << log;
  EXPECT_EQ(slurp(root / "out"), "not a folder");
  fs::remove_all(root);
}

// A read-only output folder: frames 1-2 written, then the folder made read-only (mode 0555) and the run
// resumed by a user who may not write there. Root ignores modes, so as root the child drops to
// nobody (uid/gid 65534) before exec; if it cannot, the test is skipped and says why.
TEST(Interruption, ReadOnlyOutputFolderIsAClearErrorAndKeepsEarlierFrames) {
  const fs::path root = fresh_dir("readonly");
  const fs::path out = root / "out";
  std::vector<std::string> args = simulate_2d(out);
  args[5] = "1-2";
  ASSERT_EQ(run(args, root / "first.log"), 0) << slurp(root / "first.log");
  const std::string frame2 = slurp(out / "particles" / "particles_0002.vdb");
  const std::string state2 = slurp(out / "checkpoint" / "state_0002.bin");
  const std::string stats = slurp(out / "stats.csv");
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.is_directory()) fs::permissions(e.path(), fs::perms(0555));
  fs::permissions(out, fs::perms(0555));
  for (fs::path p = root; p != p.root_path(); p = p.parent_path())  // nobody must reach and read the scene's output
    if (p.string().rfind(fs::temp_directory_path().string(), 0) == 0 && p != fs::temp_directory_path())
      fs::permissions(p, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
  args[5] = "1-4";
  const fs::path log = root / "readonly.log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout)) ::_exit(126);
    if (::geteuid() == 0 && (::setgroups(0, nullptr) != 0 || ::setresgid(65534, 65534, 65534) != 0 ||
                             ::setresuid(65534, 65534, 65534) != 0))
      ::_exit(125);
    std::vector<char*> argv{const_cast<char*>(VSLSPH_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(VSLSPH_BINARY, argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const std::string text = slurp(log);
  fs::permissions(out, fs::perms(0755));
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.is_directory()) fs::permissions(e.path(), fs::perms(0755));
  if (code == 125) GTEST_SKIP() << "running as root and cannot drop to uid 65534 to make the folder read-only";
  if (code == 127) GTEST_SKIP() << "uid 65534 cannot execute " << VSLSPH_BINARY << " (its folders are not "
                                << "world-readable)";
  EXPECT_EQ(code, 1) << text;
  // The message names the folder it cannot write to and why.
  EXPECT_NE(text.find("error: "), std::string::npos) << text;
  EXPECT_NE(text.find((out / "particles").string()), std::string::npos) << text;
  EXPECT_NE(text.find("Permission denied"), std::string::npos) << text;
  EXPECT_EQ(slurp(out / "particles" / "particles_0002.vdb"), frame2);
  EXPECT_EQ(slurp(out / "checkpoint" / "state_0002.bin"), state2);
  EXPECT_EQ(slurp(out / "stats.csv"), stats);
  EXPECT_FALSE(fs::exists(out / "particles" / "particles_0003.vdb"));
  EXPECT_FALSE(fs::exists(out / "checkpoint" / "state_0003.bin"));
  EXPECT_TRUE(temporaries(out).empty()) << temporaries(out).front();
  fs::remove_all(root);
}

}  // namespace
}  // namespace vslsph
