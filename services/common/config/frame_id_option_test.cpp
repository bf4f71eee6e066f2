#include "services/common/config/frame_id_option.h"

#include <gtest/gtest.h>

#include "services/common/testing/error_of.h"

namespace xhmap::config {
namespace {

using xhmap::testing::ErrorOf;

TEST(FrameIdOptionTest, ReadsTheValueOrTheFallback) {
  const Dictionary d = Dictionary::LoadString("frames: {base: robot1/base_link}\n", "f.yaml");
  const Dictionary frames = d.GetDictionary("frames");
  EXPECT_EQ(GetFrameId(frames, "base", "base_link"), "robot1/base_link");
  EXPECT_EQ(GetFrameId(frames, "camera", "camera_link"), "camera_link");
  d.CheckAllKeysUsed();
}

TEST(FrameIdOptionTest, NamesTheKeyAndTheRule) {
  const Dictionary d =
      Dictionary::LoadString("frames: {empty: '', slash: /base_link, dash: a-b}\n", "f.yaml");
  const Dictionary frames = d.GetDictionary("frames");
  EXPECT_EQ(ErrorOf<ConfigError>([&] { GetFrameId(frames, "empty", "x"); }),
            "f.yaml: frames.empty: got '', expected a non-empty frame id");
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              GetFrameId(frames, "slash", "x");
            }).find("frames.slash: got '/base_link', expected no leading '/'"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              GetFrameId(frames, "dash", "x");
            }).find("frames.dash: got 'a-b', expected letters, digits"),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::config
