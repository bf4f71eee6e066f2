#include "services/common/program/progress.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace xhmap::program {
namespace {

// What 'draw' wrote through a Progress on a temporary file.
template <typename Draw>
std::string Drawn(bool terminal, std::size_t total, std::size_t line_every, Draw draw) {
  std::FILE* file = std::tmpfile();
  EXPECT_NE(file, nullptr);
  if (file == nullptr) return "";
  {
    Progress progress(file, terminal, total, line_every);
    draw(progress);
  }
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file))
    text.push_back(static_cast<char>(c));
  std::fclose(file);
  return text;
}

TEST(ProgressTest, WithoutTerminalALineEveryNFramesAndAtTheEnd) {
  const std::string text = Drawn(false, 7, 3, [](Progress& p) {
    for (std::size_t i = 1; i <= 7; ++i) p.Update(i);
    p.Finish();
  });
  // Frame 2 is just before a line is due, 3 is the first due, 7 the end.
  EXPECT_EQ(text, "3/7 frames\n6/7 frames\n7/7 frames\n");
}

TEST(ProgressTest, WithoutTerminalAndUnknownTotalOnlyTheMultiples) {
  const std::string text = Drawn(false, 0, 2, [](Progress& p) {
    for (std::size_t i = 1; i <= 5; ++i) p.Update(i);
  });
  EXPECT_EQ(text, "2 frames\n4 frames\n");
}

TEST(ProgressTest, OnATerminalABarRedrawnInPlaceEndedOnce) {
  const std::string text = Drawn(true, 2, 100, [](Progress& p) {
    p.Update(1);
    p.Update(2);
    p.Finish();  // the bar ended at the total already
  });
  EXPECT_EQ(text,
            "\r[###############               ] 1/2 frames"
            "\r[##############################] 2/2 frames\n");
}

TEST(ProgressTest, FinishEndsAnOpenBarOnly) {
  EXPECT_EQ(Drawn(true, 0, 1, [](Progress& p) { p.Finish(); }), "");
  EXPECT_EQ(Drawn(true, 0, 1,
                  [](Progress& p) {
                    p.Update(4);
                    p.Finish();
                  }),
            "\r4 frames\n");
}

}  // namespace
}  // namespace xhmap::program
