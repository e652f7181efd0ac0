// main() of the window tests: a QApplication on the offscreen platform
// (no display needed) with the same explicit font `heed render` sets, so
// the screenshots do not depend on the machine.
#include <cstdlib>

#include <gtest/gtest.h>
#include <QApplication>
#include <QFont>

int main(int argc, char** argv) {
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  QApplication app(argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
