#include "engine/eval/score.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

const std::vector<std::string> kTask1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                         "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};

TEST(CompareScripts, IdenticalScriptsHaveNoErrors) { EXPECT_EQ(CompareScripts(kTask1, kTask1).Total(), 0); }

TEST(CompareScripts, CountsAnAdditionalAction) {
  // Fig. 5(c): placeRightOf(1,3) added while block 1 was lifted next to block 3.
  auto recognized = kTask1;
  recognized.insert(recognized.begin() + 1, "placeRightOf(1,3)");
  const ScriptErrors e = CompareScripts(kTask1, recognized);
  EXPECT_EQ(e.additional, 1);
  EXPECT_EQ(e.confusing, 0);
  EXPECT_EQ(e.missing, 0);
}

TEST(CompareScripts, CountsAConfusionAndAMiss) {
  auto recognized = kTask1;
  recognized[7] = "placeLeftOf(4,2)";        // wrong relation and block
  recognized.erase(recognized.begin() + 5);  // moveRight(4) not seen
  const ScriptErrors e = CompareScripts(kTask1, recognized);
  EXPECT_EQ(e.confusing, 1);
  EXPECT_EQ(e.missing, 1);
  EXPECT_EQ(e.additional, 0);
}

TEST(CompareScripts, EmptyRecognitionMissesEverything) {
  const ScriptErrors e = CompareScripts(kTask1, {});
  EXPECT_EQ(e.missing, 8);
  EXPECT_EQ(e.Total(), 8);
}

TEST(RegistrationErrors, CountsBothWaysIgnoringOrderAndRepeats) {
  EXPECT_EQ(RegistrationErrors({4}, {4}), 0);
  EXPECT_EQ(RegistrationErrors({4}, {}), 1);
  EXPECT_EQ(RegistrationErrors({4}, {3, 4, 4}), 1);
  EXPECT_EQ(RegistrationErrors({}, {1, 2}), 2);
}

}  // namespace
}  // namespace heed
