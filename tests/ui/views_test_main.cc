// main() of the views' tests: a QApplication on the offscreen platform (no
// display) with an explicit application font, so text metrics and pixels do
// not depend on the machine (architecture.md, Rendering).
#include <gtest/gtest.h>
#include <QApplication>
#include <QFont>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  return RUN_ALL_TESTS();
}
