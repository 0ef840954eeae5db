// Progress, the bar of `kpe extract`, `verify`, `import`, `decode` and `kpg
// eval`, captured in a temporary file: drawn only when enabled, rate-limited
// to ten draws a second, showing the label, the done/total in its unit and
// the time left while the total is known, ending its line; and drawn by
// default only on a terminal that is not quiet (a pseudo-terminal here).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;

// A file that holds what a Progress wrote.
class Capture {
 public:
  Capture() : file_(std::tmpfile()) {}
  ~Capture() { std::fclose(file_); }
  std::FILE* file() const { return file_; }
  std::string text() const {
    std::fflush(file_);
    std::string out;
    std::rewind(file_);
    for (int c; (c = std::fgetc(file_)) != EOF;) out.push_back(static_cast<char>(c));
    return out;
  }

 private:
  std::FILE* file_;
};

// Past the 100 ms between two draws.
void wait_for_next_draw() { std::this_thread::sleep_for(std::chrono::milliseconds(120)); }

TEST(Progress, DisabledWritesNothing) {
  const Capture capture;
  {
    Progress progress("extract", 100, capture.file(), false, "frames");
    progress.advance(10);
    wait_for_next_draw();
    progress.advance(90);
    progress.finish();
  }
  EXPECT_EQ(capture.text(), "");
}

TEST(Progress, ShowsLabelAndFramesAndEndsItsLine) {
  const Capture capture;
  Progress progress("extract", 1000, capture.file(), true, "frames");
  wait_for_next_draw();
  progress.advance(250);
  const std::string first = capture.text();
  EXPECT_EQ(first.rfind("\rextract [", 0), 0u) << first;
  EXPECT_NE(first.find("250/1000 frames"), std::string::npos) << first;
  EXPECT_NE(first.find(" 25.0%"), std::string::npos) << first;
  EXPECT_EQ(first.find('\n'), std::string::npos) << first;
  progress.advance(750);
  progress.finish();
  const std::string all = capture.text();
  const std::string last = all.substr(all.rfind('\r'));
  EXPECT_NE(last.find("1000/1000 frames"), std::string::npos) << last;
  EXPECT_NE(last.find("[##############################]"), std::string::npos) << last;
  EXPECT_NE(last.find("100.0%"), std::string::npos) << last;
  EXPECT_EQ(all.back(), '\n');
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1);
  progress.finish();  // a second finish draws nothing more
  EXPECT_EQ(capture.text(), all);
}

TEST(Progress, AnUnfinishedBarStillEndsItsLine) {
  const Capture capture;
  {
    Progress progress("verify", 10, capture.file(), true, "frames");
    wait_for_next_draw();
    progress.advance(3);
  }
  const std::string text = capture.text();
  EXPECT_NE(text.find("\rverify ["), std::string::npos) << text;
  EXPECT_NE(text.find("3/10 frames"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

// An import counts files, kpg eval motions: the bar names its unit, and a
// rate of them is a whole number, not millions.
TEST(Progress, NamesItsUnit) {
  for (const std::string unit : {"files", "motions"}) {
    const Capture capture;
    {
      Progress progress("import", 40, capture.file(), true, unit);
      wait_for_next_draw();
      progress.advance(12);
      progress.finish();
    }
    const std::string text = capture.text();
    EXPECT_NE(text.find("12/40 " + unit), std::string::npos) << text;
    EXPECT_NE(text.find(" " + unit + "/s"), std::string::npos) << text;
    EXPECT_EQ(text.find("M " + unit + "/s"), std::string::npos) << text;
    EXPECT_EQ(text.find("frames"), std::string::npos) << text;
  }
}

// While the total is known and not reached, a draw shows the time left at
// the rate so far; the final line has none, and blanks over the one before
// it.
TEST(Progress, ShowsTheTimeLeftWhileThereIsSome) {
  const Capture capture;
  Progress progress("extract", 1000, capture.file(), true, "frames");
  wait_for_next_draw();
  progress.advance(250);
  const std::string first = capture.text();
  EXPECT_NE(first.find("  ETA "), std::string::npos) << first;
  progress.advance(750);
  progress.finish();
  const std::string all = capture.text();
  const std::string last = all.substr(all.rfind('\r'));
  EXPECT_EQ(last.find("ETA"), std::string::npos) << last;
  // "\r...\n" over "\r...": as wide, so no character of the ETA stays.
  EXPECT_GE(last.size() - 1, first.size()) << "the final line leaves the ETA's characters on the terminal";
}

// A bar whose total is unknown (0) shows no time left.
TEST(Progress, NoTimeLeftWithoutATotal) {
  const Capture capture;
  Progress progress("import", 0, capture.file(), true, "files");
  wait_for_next_draw();
  progress.advance(3);
  EXPECT_EQ(capture.text().find("ETA"), std::string::npos) << capture.text();
}

TEST(Progress, TimeLeftText) {
  EXPECT_EQ(Progress::time_left_text(0), "0:00");
  EXPECT_EQ(Progress::time_left_text(0.2), "0:01");  // rounded up: time is left
  EXPECT_EQ(Progress::time_left_text(59), "0:59");
  EXPECT_EQ(Progress::time_left_text(61), "1:01");
  EXPECT_EQ(Progress::time_left_text(3599), "59:59");
  EXPECT_EQ(Progress::time_left_text(3723), "1:02:03");
  EXPECT_EQ(Progress::time_left_text(-5), "0:00");
}

// Draws are at least 100 ms apart, so a run of E seconds draws at most
// E / 0.1 times; one lasting over 0.1 s draws at least once.
TEST(Progress, DrawsAtMostTenTimesASecond) {
  const Capture capture;
  Progress progress("extract", 1 << 30, capture.file(), true, "frames");
  const auto start = Clock::now();
  double elapsed = 0;
  for (int64_t calls = 0; elapsed < 0.35; ++calls) {
    progress.advance(1);
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  const std::string text = capture.text();
  const auto draws = std::count(text.begin(), text.end(), '\r');
  EXPECT_GE(draws, 1);
  EXPECT_LE(draws, static_cast<int64_t>(elapsed / 0.1) + 1) << elapsed << " s";
}

TEST(Progress, DrawsByDefaultOnlyOnATerminalThatIsNotQuiet) {
  const Capture capture;
  EXPECT_FALSE(Progress::draws_on(capture.file(), false));
  EXPECT_FALSE(Progress::draws_on(capture.file(), true));
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0) << "no pseudo-terminal";
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  std::FILE* terminal = std::fopen(ptsname(master), "w");
  ASSERT_NE(terminal, nullptr) << ptsname(master);
  EXPECT_TRUE(Progress::draws_on(terminal, false));
  EXPECT_FALSE(Progress::draws_on(terminal, true));
  std::fclose(terminal);
  close(master);
}

}  // namespace
}  // namespace kpe
